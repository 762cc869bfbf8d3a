"""Dataset format round trip, resumability, determinism and worker-count independence."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from services.cli.dataset_command import app
from services.tactile.datasets import STORED_SIZE, DatasetIndex, difference_frames, generate, load_press
from services.tactile.datasets.dataset import INDEX_COLUMNS
from services.tactile.datasets.generators import (
    ARM_AIM_MAX_MM,
    ARM_AIM_SD_MM,
    ARM_KINDS,
    FINETUNE_OBJECTS,
    FRUIT_GROUPS,
    get,
)

ANALYTIC = [("hardness-pretrain", 5), ("hardness-finetune", 7), ("hardness-unseen-shapes", 4)]


def _files(root: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((root / "presses").glob("*.npz"))}


def _check_dataset(root: Path, name: str, n: int) -> DatasetIndex:
    index = DatasetIndex(root)
    card = index.card
    assert card["name"] == name and card["counts"]["presses"] == n == len(index)
    assert {"mujoco", "numpy", "opencv"} <= set(card["versions"])
    assert card["sensor_setup"]["name"] == get(name).setup
    assert sum(card["shore00_histogram"]["counts"]) == n
    with open(root / "index.csv", newline="") as f:
        assert tuple(csv.DictReader(f).fieldnames or ()) == INDEX_COLUMNS
    for row in index:
        reference, frames, meta = index.load(row)
        assert reference.shape == (STORED_SIZE, STORED_SIZE, 3) and reference.dtype == np.uint8
        assert frames.shape == (8, STORED_SIZE, STORED_SIZE, 3) and frames.dtype == np.uint8
        assert meta["id"] == row.id and meta["shore00"] == row.shore00 and len(meta["depths_mm"]) == 8
        assert np.allclose(np.diff(meta["depths_mm"]), 0.25)
        assert not np.array_equal(frames[0], frames[-1])  # the press goes deeper
    return index


@pytest.mark.parametrize(("name", "n"), ANALYTIC)
def test_analytic_dataset_round_trip_resume_and_determinism(tmp_path: Path, name: str, n: int) -> None:
    first = generate(name, tmp_path / "a", n=n, seed=3, progress=False)
    assert first.written == n and first.skipped == 0
    _check_dataset(tmp_path / "a", name, n)
    files = _files(tmp_path / "a")
    mtimes = {p: p.stat().st_mtime_ns for p in (tmp_path / "a" / "presses").glob("*.npz")}

    again = generate(name, tmp_path / "a", n=n, seed=3, progress=False)
    assert again.written == 0 and again.skipped == n
    assert {p: p.stat().st_mtime_ns for p in mtimes} == mtimes

    generate(name, tmp_path / "b", n=n, seed=3, progress=False)
    assert _files(tmp_path / "b") == files  # byte-identical: same seed, same files
    assert (tmp_path / "b" / "index.csv").read_text() == (tmp_path / "a" / "index.csv").read_text()
    generate(name, tmp_path / "c", n=n, seed=4, progress=False)
    assert _files(tmp_path / "c") != files


def test_one_and_two_workers_give_identical_files(tmp_path: Path) -> None:
    generate("hardness-pretrain", tmp_path / "w1", n=4, workers=1, progress=False)
    generate("hardness-pretrain", tmp_path / "w2", n=4, workers=2, progress=False)
    assert _files(tmp_path / "w1") == _files(tmp_path / "w2")


def test_a_smaller_n_is_a_prefix_and_resuming_adds_only_the_rest(tmp_path: Path) -> None:
    generate("hardness-unseen-shapes", tmp_path / "small", n=2, progress=False)
    small = _files(tmp_path / "small")
    grown = generate("hardness-unseen-shapes", tmp_path / "small", n=4, progress=False)
    assert grown.written == 2 and grown.skipped == 2
    assert {k: v for k, v in _files(tmp_path / "small").items() if k in small} == small


def test_finetune_covers_the_seven_objects_in_their_pose_ranges(tmp_path: Path) -> None:
    generate("hardness-finetune", tmp_path, n=14, progress=False)
    index = DatasetIndex(tmp_path)
    assert index.groups() == sorted(name for name, *_ in FINETUNE_OBJECTS)
    assert all(abs(r.x_mm) <= 5 and abs(r.y_mm) <= 5 and 0 <= r.yaw_deg <= 45 for r in index)
    assert sorted({r.shore00 for r in index}) == [62.0, 66.0, 70.0, 74.0, 77.0, 80.0, 88.0]


def test_fruit_through_the_arm(tmp_path: Path) -> None:
    result = generate("fruit-ripeness", tmp_path, n=2, progress=False)
    assert result.written == 2
    index = _check_dataset(tmp_path, "fruit-ripeness", 2)
    assert [(r.kind, r.ripeness) for r in index] == [("mango", "unripe"), ("mango", "ripe")]
    assert index.rows[0].shore00 > index.rows[1].shore00  # unripe is firmer
    _, _, meta = index.load(0)
    assert meta["source"] == "arm" and meta["setup"] == "B" and isinstance(meta["contact_fired"], bool)
    generate("fruit-ripeness", tmp_path / "again", n=1, progress=False)
    assert _files(tmp_path / "again") == {k: v for k, v in _files(tmp_path).items() if k == "000000.npz"}


def test_arm_presses_keep_the_fruit_kinds_out_and_spread_over_the_workspace() -> None:
    from sim_rig.objects.catalogue import REFERENCE_SHAPES, kind
    from sim_rig.scene import Workspace

    plans = [get("hardness-arm").plan(i, 0) for i in range(3 * len(ARM_KINDS))]
    assert {p.kind for p in plans} == set(ARM_KINDS) and not set(ARM_KINDS) & {k for k, _ in FRUIT_GROUPS}
    assert all(Workspace().contains(p.params["table_x_m"], p.params["table_y_m"]) for p in plans)
    for p in plans:
        if p.kind in REFERENCE_SHAPES:
            assert p.ripeness is None and 20 <= p.shore00 <= 95
        else:
            low, high = kind(p.kind).stage(p.ripeness).shore00
            assert low <= p.shore00 <= high
    assert {p.split for p in plans} == {"train", "val", "test"}
    aims = np.array([(p.x_mm, p.y_mm) for p in plans])  # off the top by a centroid's error (generator 1.6)
    assert np.abs(aims).max() <= ARM_AIM_MAX_MM and 0.7 * ARM_AIM_SD_MM < aims.std() < 1.3 * ARM_AIM_SD_MM
    assert all(get("fruit-ripeness").plan(i, 0).x_mm == 0.0 for i in range(4))  # the test set aims at the top
    # the reference shapes span the scale the product reads (1.7.0; 1.6.0 stopped at 80 while produce reaches 95)
    plans = [get("hardness-arm").plan(i, 0) for i in range(20 * len(ARM_KINDS))]
    shapes = [p.shore00 for p in plans if p.kind in REFERENCE_SHAPES]
    assert min(shapes) < 30 and max(shapes) > 88


def test_an_arm_press_on_a_reference_cube(tmp_path: Path) -> None:
    generate("hardness-arm", tmp_path, n=1, progress=False)
    index = _check_dataset(tmp_path, "hardness-arm", 1)
    assert index.rows[0].kind == "cube" and index.rows[0].contact_fired


def test_load_press_rejects_a_wrong_layout(tmp_path: Path) -> None:
    bad = tmp_path / "bad.npz"
    np.savez(bad, frames=np.zeros((3, 4, 4, 3), np.uint8), meta=np.frombuffer(b"{}", np.uint8))
    with pytest.raises(ValueError, match="uint8 frames"):
        load_press(bad)


def test_difference_frames() -> None:
    rng = np.random.default_rng(0)
    reference = rng.integers(0, 256, (16, 16, 3), dtype=np.uint8)
    frames = rng.integers(0, 256, (8, 16, 16, 3), dtype=np.uint8)
    two = difference_frames(reference, frames)
    assert two.shape == (2, 16, 16, 3) and two.dtype == np.float32
    assert np.array_equal(two[1], frames[7].astype(np.float32) - frames[0])
    four = difference_frames(reference, frames, picks=(1, 3, 5, 7))
    assert four.shape == (4, 16, 16, 3) and np.array_equal(four[0], two[0])
    against_ref = difference_frames(reference, frames, against="reference")
    assert np.array_equal(against_ref[0], frames[1].astype(np.float32) - reference)
    with pytest.raises(ValueError):
        difference_frames(reference, frames, picks=(0, 8))


def test_cli_generate_and_info(tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(app, ["generate", "hardness-pretrain", "--out", str(tmp_path), "--n", "2"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout.strip().splitlines()[-1])["written"] == 2
    shown = runner.invoke(app, ["info", str(tmp_path)])
    assert shown.exit_code == 0 and json.loads(shown.stdout)["counts"]["presses"] == 2
    assert runner.invoke(app, ["generate", "no-such-set", "--out", str(tmp_path)]).exit_code != 0
    assert runner.invoke(app, ["info", str(tmp_path / "missing")]).exit_code == 1
