"""MULSA demonstration datasets: write → read round trip, the LeRobot v3 layout, the sample contract,
resuming, the CLI."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from services.mulsa.actions import packing_label
from services.mulsa.datasets import iter_samples, read_episodes, read_frames, read_table
from services.mulsa.datasets.episodes import plan
from services.mulsa.datasets.index import read_tasks, write_index
from services.mulsa.datasets.info import dataset_info
from services.mulsa.datasets.layout import STREAMS, audio_path, data_path, image_dir
from services.mulsa.datasets.record import EpisodeRecord
from services.mulsa.datasets.samples import history_indices, recent_audio, split_actions
from services.mulsa.datasets.storage import is_written, remove_partial, write_episode
from tests.services.mulsa.helpers import tiny_policy  # at the top: torchvision before any EGL render (PolicyDriver)

H, W = 24, 32


def _record(index: int, steps: int, rng: np.random.Generator) -> EpisodeRecord:
    episode = plan("packing", ("hard_slanted", "soft_slanted"), index + 1, seed=3)[index]
    frames = {s: rng.integers(0, 256, (steps, H, W, 3), dtype=np.uint8) for s in STREAMS}
    table = {
        "action": rng.integers(0, 27, steps).astype(np.int16),
        "pose": rng.normal(size=(steps, 6)).astype(np.float32),
        "torques": rng.normal(size=(steps, 7)).astype(np.float32),
        "scale_g": rng.normal(size=steps).astype(np.float32),
        "shear_mm": rng.normal(size=(steps, 2)).astype(np.float32),
        "time_s": (np.arange(steps) / 10).astype(np.float32),
        "success": np.arange(steps) == steps - 1,
        "truth_bump_n": np.where(rng.random(steps) < 0.5, np.nan, rng.random(steps)).astype(np.float32),
    }
    audio = (0.1 * rng.normal(size=(2, steps * 4410))).astype(np.float32)
    meta = {**episode.as_dict(), "length": steps, "success": index % 2 == 0, "seconds": 1.25 + index}
    if index == 1:
        meta["pour_error_g"] = -0.375  # a summary figure only some episodes have: null in the others' rows
    return EpisodeRecord(episode, frames, table, audio, meta)


def _dataset(tmp_path, lengths=(12, 40)) -> list[EpisodeRecord]:
    rng = np.random.default_rng(0)
    records = [_record(i, n, rng) for i, n in enumerate(lengths)]
    for r in reversed(records):  # parallel workers finish in any order
        write_episode(tmp_path, r)
    write_index(tmp_path, [r.plan.index for r in records])
    return records


def test_round_trip_gives_back_the_same_arrays(tmp_path) -> None:
    records = _dataset(tmp_path)
    assert read_episodes(tmp_path) == [r.meta for r in records]
    for r in records:
        table = read_table(tmp_path, r.plan.index)
        assert sorted(table) == sorted([*r.table, "audio"])
        np.testing.assert_array_equal(table["audio"], r.audio)
        assert table["audio"].dtype == np.float32
        for key, value in r.table.items():
            np.testing.assert_array_equal(table[key], value)
            assert table[key].dtype == value.dtype and table[key].shape == value.shape
        for stream in STREAMS:
            np.testing.assert_array_equal(read_frames(tmp_path, stream, r.plan.index), r.frames[stream])


def test_files_follow_the_lerobot_v3_layout(tmp_path) -> None:
    _dataset(tmp_path)
    assert data_path(tmp_path, 1) == tmp_path / "data/chunk-000/episode-000001.parquet"
    assert audio_path(tmp_path, 1) == tmp_path / "audio/chunk-000/episode-000001.npy"
    assert (image_dir(tmp_path, "wrist", 1) / "frame-000039.png").is_file()
    assert image_dir(tmp_path, "wrist", 1) == tmp_path / "images/observation.images.wrist/episode-000001"
    data = pq.read_table(data_path(tmp_path, 1))
    assert data.column_names[:4] == ["index", "episode_index", "frame_index", "task_index"]
    assert {"action", "observation.state", "observation.torques", "observation.scale_g", "observation.shear_mm",
            "timestamp", "next.success", "truth_bump_n"} <= set(data.column_names)
    assert data.column("index").to_pylist() == list(range(12, 52))  # dataset-wide: after episode 0's 12 frames
    assert data.column("frame_index").to_pylist() == list(range(40))
    assert set(data.column("episode_index").to_pylist()) == {1} and set(data.column("task_index").to_pylist()) == {0}
    state = data.schema.field("observation.state").type
    assert pa.types.is_fixed_size_list(state) and (state.list_size, state.value_type) == (6, pa.float32())
    episodes = pq.read_table(tmp_path / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert [(e["episode_index"], e["length"], e["dataset_from_index"], e["dataset_to_index"]) for e in episodes] == \
        [(0, 12, 0, 12), (1, 40, 12, 52)]
    assert episodes[0]["tasks"] == read_tasks(tmp_path) and len(read_tasks(tmp_path)) == 1
    assert episodes[0]["pour_error_g"] is None and episodes[1]["pour_error_g"] == -0.375
    assert pq.read_table(tmp_path / "meta/tasks.parquet").column("task_index").to_pylist() == [0]
    sensors = SimpleNamespace(image_hw=(H, W), tactile_hw=(H, W), control_hz=10)
    info = dataset_info(tmp_path, read_episodes(tmp_path), "packing", sensors, 27)
    assert (info["codebase_version"], info["fps"], info["total_episodes"], info["total_frames"]) == ("v3.0", 10, 2, 52)
    features = info["features"]
    assert features["observation.state"]["shape"] == [6] and features["observation.state"]["names"][3] == "roll"
    assert features["action"] == {**features["action"], "dtype": "int16", "shape": [1], "num_classes": 27}
    assert features["next.success"]["dtype"] == "bool" and features["index"]["dtype"] == "int64"
    assert features["observation.images.tactile"]["dtype"] == "image"
    assert info["audio"]["samples_per_step"] == 4410 and "audio" not in features  # an extra: no v3 audio type
    assert info["data_path"].format(chunk_index=0, episode_index=1) == "data/chunk-000/episode-000001.parquet"


def test_an_interrupted_episode_is_not_counted_and_the_index_is_rebuilt(tmp_path) -> None:
    rng = np.random.default_rng(1)
    first, second = _record(0, 5, rng), _record(1, 7, rng)
    write_episode(tmp_path, second)
    assert is_written(tmp_path, 1) and not is_written(tmp_path, 0)
    assert pq.read_table(data_path(tmp_path, 1)).column("index").to_pylist()[0] == 0  # not yet known
    # an interrupted write of episode 0: its images landed, the parquet file (written last) did not
    (tmp_path / "data/chunk-000/.episode-000000.parquet.tmp").write_bytes(b"half")
    (image_dir(tmp_path, "table", 0).parent / ".episode-000000.tmp").mkdir(parents=True)
    remove_partial(tmp_path)
    assert not list(tmp_path.rglob(".*.tmp"))
    write_index(tmp_path, [1])
    assert [m["index"] for m in read_episodes(tmp_path)] == [1]
    write_episode(tmp_path, first)  # the resumed run
    write_index(tmp_path, [0, 1])
    assert pq.read_table(data_path(tmp_path, 1)).column("index").to_pylist() == list(range(5, 12))
    assert read_episodes(tmp_path) == [first.meta, second.meta]
    np.testing.assert_array_equal(read_table(tmp_path, 1)["pose"], second.table["pose"])


def test_samples_follow_the_contract(tmp_path) -> None:
    records = _dataset(tmp_path)
    samples = list(iter_samples(tmp_path, "all"))
    assert len(samples) == sum(len(r.table["action"]) for r in records)
    by_key = {(s["episode"], s["step"]): s for s in samples}
    r = records[1]
    s = by_key[(1, 30)]
    assert s["task"] == "packing" and isinstance(s["action"], int)
    assert s["action"] == int(r.table["action"][30])
    for stream in STREAMS:
        assert s[stream].shape == (6, H, W, 3) and s[stream].dtype == np.uint8
        np.testing.assert_array_equal(s[stream], r.frames[stream][[5, 10, 15, 20, 25, 30]])
    np.testing.assert_array_equal(s["tactile_first"], r.frames["tactile"][0])
    assert s["audio"].shape == (2, 48000) and s["audio"].dtype == np.float32
    np.testing.assert_array_equal(s["torques"], r.table["torques"][[5, 10, 15, 20, 25, 30]])
    np.testing.assert_array_equal(s["pose"], r.table["pose"][30])
    early = by_key[(1, 3)]
    np.testing.assert_array_equal(early["table"][:5], np.repeat(r.frames["table"][:1], 5, axis=0))
    # 3 s window ending at step 3's end (0.4 s in): all but the last 0.4 s is padding
    assert not early["audio"][:, : 48000 - 6400].any()
    assert np.abs(early["audio"][:, -6400:]).mean() > 0.01


def test_split_actions_are_the_samples_labels_without_the_frames(tmp_path) -> None:
    _dataset(tmp_path, lengths=(12, 40, 9))
    for split in ("train", "val", "all"):
        expected = [s["action"] for s in iter_samples(tmp_path, split)]
        assert split_actions(tmp_path, split).tolist() == expected
    with pytest.raises(ValueError, match="split must be one of"):
        split_actions(tmp_path, "test")


def test_recent_audio_window_and_history_indices() -> None:
    t = np.arange(10 * 44100) / 44100
    raw = np.stack([np.sin(2 * np.pi * 300 * t), np.sin(2 * np.pi * 1000 * t)]).astype(np.float32)
    early = recent_audio(raw, 22050)  # 0.5 s in: all but the last 0.5 s is padding
    assert early.shape == (2, 48000) and not early[:, :40000].any()
    late = recent_audio(raw, 8 * 44100)  # the 3 s ending at 8 s: a 300 Hz / 1000 Hz tone at 16 kHz
    expected = np.stack([np.sin(2 * np.pi * f * (5 + np.arange(48000) / 16000)) for f in (300, 1000)])
    np.testing.assert_allclose(late[:, 1000:-1000], expected[:, 1000:-1000], atol=2e-3)
    # only the audio up to `end` counts: what comes later does not change the window
    cut = raw.copy()
    cut[:, 8 * 44100:] = 0
    np.testing.assert_array_equal(recent_audio(cut, 8 * 44100), late)
    np.testing.assert_array_equal(history_indices(7), [0, 0, 0, 0, 2, 7])


def test_splits_hold_every_fifth_episode_of_each_variant_out() -> None:
    episodes = plan("packing", ("a", "b", "c", "d"), 40, seed=0)
    val = [e.index for e in episodes if e.split == "val"]
    assert val == [16, 17, 18, 19, 36, 37, 38, 39]
    assert plan("packing", ("a", "b", "c", "d"), 40, seed=0) == episodes
    assert [e.seed for e in plan("packing", ("a",), 3, seed=1)] != [e.seed for e in plan("packing", ("a",), 3, seed=0)]
    with pytest.raises(ValueError):
        next(iter_samples("/nonexistent", "test"))


@pytest.mark.slow
def test_cli_generates_a_packing_episode_and_resumes(tmp_path) -> None:
    from services.cli.dataset_command import app

    runner = CliRunner()
    args = ["generate", "mulsa-packing", "--out", str(tmp_path), "--episodes", "1"]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    assert json.loads(first.output.strip().splitlines()[-1])["written"] == 1
    again = runner.invoke(app, args)
    assert json.loads(again.output.strip().splitlines()[-1])["skipped"] == 1
    card = json.loads((tmp_path / "card.json").read_text())
    assert card["expert"]["hard_slanted"]["success_rate"] == 1.0
    assert card["expert_version"] == 1
    # resuming a folder labelled by another expert would mix two policies in one dataset
    (tmp_path / "card.json").write_text(json.dumps({**card, "expert_version": 2}))
    mixed = runner.invoke(app, args)
    assert mixed.exit_code != 0 and "expert version 2" in str(mixed.exception)
    (tmp_path / "card.json").write_text(json.dumps(card))
    info = json.loads((tmp_path / "meta/info.json").read_text())
    assert info["codebase_version"] == "v3.0" and info["total_episodes"] == 1
    assert info["total_frames"] == card["counts"]["steps"] == len(read_table(tmp_path, 0)["action"])
    assert info["features"]["observation.images.table"]["shape"] == [96, 128, 3]
    samples = list(iter_samples(tmp_path, "train"))
    assert samples and samples[0]["table"].shape == (6, 96, 128, 3)
    labels = {s["action"] for s in samples}
    assert len(labels) >= 3  # align, descend, back off
    bad = runner.invoke(app, ["generate", "mulsa-stacking", "--out", str(tmp_path)])
    assert bad.exit_code != 0


def test_episode_playback_writes_strips_and_spectrograms(tmp_path) -> None:
    import cv2

    from services.mulsa.datasets.playback import write_episode_views

    _dataset(tmp_path / "ds")
    written = write_episode_views(tmp_path / "ds", 1, tmp_path / "view", tiles=4)
    assert [p.name for p in written] == ["episode_000001_table.png", "episode_000001_wrist.png",
                                         "episode_000001_tactile.png", "episode_000001_audio_gripper.png",
                                         "episode_000001_audio_base_or_cup.png"]
    strip = cv2.imread(str(written[0]))
    assert strip.shape == (192, 4 * 256, 3)
    with pytest.raises(KeyError):
        write_episode_views(tmp_path / "ds", 9, tmp_path / "view")


@pytest.mark.slow
def test_dagger_episodes_are_driven_by_the_policy_and_labelled_by_the_expert(tmp_path) -> None:
    """Episode 0 by the expert, then episode 1 with an untrained policy driving: the episode differs from the
    expert's own episode 1, every stored label is the expert's reaction (an align, descend or bump move, not a
    random one of 27), and the card says who drove what."""
    from services.cli.dataset_command import app

    runner = CliRunner()
    expert_only, mixed = tmp_path / "expert", tmp_path / "dagger"
    for folder, count in ((expert_only, "2"), (mixed, "1")):
        result = runner.invoke(app, ["generate", "mulsa-packing", "--out", str(folder), "--episodes", count])
        assert result.exit_code == 0, result.output
    policy = tiny_policy(tmp_path / "policy")
    card_path = policy / "card.json"  # a training prior, so the policy can drive as deployed with a correction
    card = json.loads(card_path.read_text())
    card_path.write_text(json.dumps({**card, "class_counts": [1] * 12 + [100] + [1] * 14}))
    driven = runner.invoke(app, ["generate", "mulsa-packing", "--out", str(mixed), "--episodes", "2",
                                 "--policy", str(policy), "--beta", "0.25", "--prior-correction", "1"])
    assert driven.exit_code == 0, driven.output
    episodes = {r["index"]: r for r in read_episodes(mixed)}
    assert episodes[0]["driver"] == "expert" and episodes[1]["driver"] == "policy"
    assert episodes[1]["prior_correction"] == 1.0 and "prior_correction" not in episodes[0]
    assert 0 < episodes[1]["policy_steps"] < episodes[1]["length"]  # beta 0.25: the expert drove some steps
    np.testing.assert_array_equal(read_table(mixed, 0)["action"], read_table(expert_only, 0)["action"])
    labels, own = read_table(mixed, 1)["action"], read_table(expert_only, 1)["action"]
    assert len(labels) != len(own) or not np.array_equal(labels, own)
    assert set(labels.tolist()) <= EXPERT_LABELS
    drivers = json.loads((mixed / "card.json").read_text())["drivers"]
    assert drivers["expert"]["episodes"] == 1
    (key,) = (k for k in drivers if k.startswith("policy"))
    assert key == "policy mulsa beta 0.25 prior 1"
    assert drivers[key]["episodes"] == 1 and drivers[key]["policy_steps"] == episodes[1]["policy_steps"]
    assert runner.invoke(app, ["generate", "hardness-pretrain", "--out", str(tmp_path / "h"), "--n", "1",
                               "--policy", str(policy)]).exit_code != 0


# what the packing expert ever answers: align (x, y ± or stay, z stay), descend, the four bump reactions
EXPERT_LABELS = {packing_label(ix, iy, 1) for ix in range(3) for iy in range(3) if (ix, iy) != (1, 1)} | {
    packing_label(1, 1, 0)}


def test_a_rollout_crosses_to_a_worker_and_refuses_bad_weights(tmp_path) -> None:
    from services.mulsa.datasets.dagger import Rollout

    rollout = Rollout(tmp_path / "policy", beta=0.25, prior_correction=1.0)
    assert Rollout.from_dict(rollout.as_dict()) == rollout
    assert Rollout.from_dict({"policy_dir": str(tmp_path), "beta": 0.5}).prior_correction == 0.0  # older plans
    with pytest.raises(ValueError, match="beta"):
        Rollout(tmp_path, beta=1.5)
    with pytest.raises(ValueError, match="prior_correction"):
        Rollout(tmp_path, prior_correction=-1.0)
