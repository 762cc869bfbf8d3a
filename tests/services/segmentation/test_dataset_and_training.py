"""Rig-render dataset round trip, a tiny training run, bit-identical reload, and the shipped model card."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from services.segmentation.dataset import (
    Sample,
    class_map,
    generate_dataset,
    read_sample,
    sample_paths,
    scene_for,
    write_sample,
)
from services.segmentation.inference import DEPTH_SCALE_M, MissingDepth, depth_plane, predict_classes
from services.segmentation.labels import PRODUCE_CLASSES
from services.segmentation.model import UNet, UNetConfig, with_depth_input
from services.segmentation.store import DEFAULT_MODEL_ID, MODELS_DIR, load_model
from services.segmentation.training import NoDepthInRenders, TrainConfig, split, train


def test_scene_seeds_are_deterministic_and_disjoint_between_dataset_seeds() -> None:
    assert scene_for(0, 3) == scene_for(0, 3)
    assert scene_for(0, 3).seed != scene_for(1, 3).seed
    counts = {len(scene_for(0, i).objects) for i in range(40)}
    assert counts <= set(range(1, 7)) and len(counts) >= 4


def test_class_map_follows_the_instance_map() -> None:
    instances = np.array([[0, 1], [2, 2]], np.int16)
    classes = class_map(instances, ["lime", "kiwi"])
    assert classes.tolist() == [[0, PRODUCE_CLASSES.index("lime")], [PRODUCE_CLASSES.index("kiwi")] * 2]


@pytest.mark.slow
def test_rendered_dataset_round_trips_with_exact_labels(tmp_path: Path) -> None:
    card = generate_dataset(tmp_path, 2, seed=7, command="test")
    paths = sample_paths(tmp_path)
    assert len(paths) == 2 and card["scenes"] == 2 and json.loads((tmp_path / "card.json").read_text()) == card
    sample = read_sample(paths[0])
    assert sample.scene.seed == scene_for(7, 0).seed and sample.scene.objects == scene_for(7, 0).objects
    assert sample.rgb.shape == (480, 640, 3) and sample.rgb.dtype == np.uint8
    assert set(np.unique(sample.instances)) == set(range(len(sample.scene.objects) + 1))  # every object visible
    assert (sample.classes == class_map(sample.instances, [o.kind for o in sample.scene.objects])).all()
    assert sample.depth is not None and sample.depth.shape == (480, 640) and sample.depth.dtype == np.float32
    table, objects = sample.depth[sample.instances == 0], sample.depth[sample.instances > 0]
    assert (table > 0.3).mean() > 0.99 and np.median(objects) < np.median(table)  # objects stand above the table
    again = tmp_path / "again.npz"
    write_sample(again, sample)
    back = read_sample(again)
    assert (back.rgb == sample.rgb).all() and (back.instances == sample.instances).all()
    assert back.depth is not None and np.array_equal(back.depth, sample.depth)
    assert back.scene == sample.scene


def _synthetic(tmp_path: Path, colours: tuple = ((60, 160, 40), (120, 90, 50)), depth: bool = False) -> Path:
    """Two 64×64 'scenes' (a lime and a kiwi square on a table colour, the kiwi 4 cm nearer the camera than
    the lime), written like rendered ones."""
    folder = tmp_path / "data"
    folder.mkdir()
    for i, (kind, colour, height_m) in enumerate([("lime", colours[0], 0.02), ("kiwi", colours[1], 0.06)]):
        rgb = np.full((64, 64, 3), (160, 130, 100), np.uint8)
        instances = np.zeros((64, 64), np.int16)
        rgb[16:40, 20:44], instances[16:40, 20:44] = colour, 1
        metres = np.full((64, 64), 0.6, np.float32)
        metres[16:40, 20:44] -= height_m
        write_sample(folder / f"scene_{i:05d}.npz", Sample(rgb, class_map(instances, [kind]), instances,
                                                           scene_for(0, 0), metres if depth else None))
    return folder


def test_the_validation_split_takes_the_last_scenes_and_none_at_fraction_zero() -> None:
    paths = [Path(f"scene_{i:05d}.npz") for i in range(20)]
    assert split(paths, 0.1) == (paths[:18], paths[18:])
    assert split(paths, 0.0) == (paths, [])
    assert split(paths[:1], 0.5) == (paths[:1], [])


def test_the_depth_plane_is_metres_around_the_working_distance_and_zero_without_a_reading() -> None:
    plane = depth_plane(np.array([[0.6, 0.6 - DEPTH_SCALE_M], [0.0, np.nan]], np.float32))
    assert np.allclose(plane, [[0.0, -1.0], [0.0, 0.0]]) and plane.dtype == np.float32


def test_an_rgb_model_widened_for_depth_computes_the_same_logits_whatever_the_depth() -> None:
    torch.manual_seed(0)
    rgb_net = UNet(UNetConfig(classes=5, widths=(8, 16), fold=2)).eval()
    rgbd_config = UNetConfig(classes=5, widths=(8, 16), fold=2, depth=True)
    rgbd_net = UNet(rgbd_config).eval()
    rgbd_net.load_state_dict(with_depth_input(rgb_net.state_dict(), rgbd_config))
    rgb = np.random.default_rng(0).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    depth = np.random.default_rng(1).uniform(0.4, 0.8, (32, 32)).astype(np.float32)
    assert np.allclose(predict_classes(rgb_net, rgb)[1], predict_classes(rgbd_net, rgb, depth)[1], atol=1e-5)
    with pytest.raises(MissingDepth):
        predict_classes(rgbd_net, rgb)


def test_an_rgbd_model_cannot_train_on_renders_without_depth(tmp_path: Path) -> None:
    with pytest.raises(NoDepthInRenders):
        train(_synthetic(tmp_path), tmp_path / "model", TrainConfig(steps=1, depth=True))


@pytest.mark.slow
def test_an_rgbd_model_tells_apart_two_kinds_of_one_colour_by_their_height(tmp_path: Path) -> None:
    same = ((90, 120, 60), (90, 120, 60))
    data = _synthetic(tmp_path, colours=same, depth=True)
    config = TrainConfig(steps=200, batch=4, crop=32, lr=1e-2, widths=(8, 16), fold=2, val_fraction=0.0,
                         object_crop_p=1.0, depth=True)
    train(data, tmp_path / "model", config, command="test")
    network = load_model(tmp_path / "model").network
    for path, kind in zip(sample_paths(data), ("lime", "kiwi"), strict=True):
        sample = read_sample(path)
        classes = predict_classes(network, sample.rgb, sample.depth)[0]
        assert (classes[20:36, 24:40] == PRODUCE_CLASSES.index(kind)).mean() > 0.9, kind


@pytest.mark.slow
def test_tiny_training_run_learns_saves_and_reloads_bit_identically(tmp_path: Path) -> None:
    data = _synthetic(tmp_path)
    config = TrainConfig(steps=30, batch=4, crop=32, lr=1e-2, widths=(8, 16), fold=2, val_fraction=0.0)
    card = train(data, tmp_path / "model", config, command="test")
    assert card["train"]["steps"] == 30 and np.isfinite(card["train"]["final_loss"])
    first, second = load_model(tmp_path / "model"), load_model(tmp_path / "model")
    rgb = read_sample(sample_paths(data)[0]).rgb
    a, b = predict_classes(first.network, rgb)[1], predict_classes(second.network, rgb)[1]
    assert np.array_equal(a, b)
    classes = predict_classes(first.network, rgb)[0]
    assert (classes[20:36, 24:40] == PRODUCE_CLASSES.index("lime")).mean() > 0.9  # 30 steps learn a square
    assert (classes[:8] == 0).mean() > 0.9


def test_the_shipped_model_loads_and_its_card_says_how_it_was_made() -> None:
    loaded = load_model(MODELS_DIR / DEFAULT_MODEL_ID)
    card = loaded.card
    assert loaded.classes == list(PRODUCE_CLASSES)
    for key in ("data", "command", "train", "validation", "heldout"):
        assert key in card, key
    assert "seed" in card["train"] and card["data"]["scenes"] > 0 and card["heldout"]["objects"] > 0
    torch.manual_seed(0)
    assert loaded.network.config.depth  # RGB-D: depth tells apart kinds of one colour
    x = torch.rand(1, loaded.network.config.in_planes, 64, 64)
    with torch.no_grad():
        assert loaded.network(x).shape == (1, len(PRODUCE_CLASSES), 64, 64)
