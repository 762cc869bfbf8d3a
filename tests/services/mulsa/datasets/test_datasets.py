"""MULSA demonstration datasets: write → read round trip, the sample contract, resuming, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from services.mulsa.datasets import iter_samples
from services.mulsa.datasets.episodes import plan
from services.mulsa.datasets.record import EpisodeRecord
from services.mulsa.datasets.samples import audio_window, history_indices
from services.mulsa.datasets.storage import STREAMS, read_frames, read_table, write_atomic, write_episode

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
    }
    audio = (0.1 * rng.normal(size=(2, steps * 4410))).astype(np.float32)
    meta = {**episode.as_dict(), "length": steps, "success": True}
    return EpisodeRecord(episode, frames, table, audio, meta)


def _dataset(tmp_path, lengths=(12, 40)) -> list[EpisodeRecord]:
    rng = np.random.default_rng(0)
    records = [_record(i, n, rng) for i, n in enumerate(lengths)]
    for r in records:
        write_episode(tmp_path, r)
    write_atomic(tmp_path / "meta" / "episodes.jsonl", "".join(json.dumps(r.meta) + "\n" for r in records))
    return records


def test_round_trip_gives_back_the_same_arrays(tmp_path) -> None:
    records = _dataset(tmp_path)
    for r in records:
        table = read_table(tmp_path, r.plan.stem)
        np.testing.assert_array_equal(table["audio"], r.audio)
        for key, value in r.table.items():
            np.testing.assert_array_equal(table[key], value)
            assert table[key].dtype == value.dtype
        for stream in STREAMS:
            np.testing.assert_array_equal(read_frames(tmp_path, stream, r.plan.stem), r.frames[stream])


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


def test_audio_window_and_history_indices() -> None:
    audio16 = np.arange(2 * 16000, dtype=np.float32).reshape(2, 16000)
    window = audio_window(audio16, 4, 1600)
    assert window.shape == (2, 48000)
    np.testing.assert_array_equal(window[:, -8000:], audio16[:, :8000])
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
