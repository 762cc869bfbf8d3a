"""The closed loop's history gives the policy what a dataset step gives it: the sample built tick by tick
from an episode equals `iter_samples` over the same episode written to disk."""

from __future__ import annotations

import numpy as np
import pytest

from services.mulsa.datasets import iter_samples, read_frames, read_table
from services.mulsa.datasets.episodes import plan
from services.mulsa.datasets.index import write_index
from services.mulsa.datasets.layout import STREAMS
from services.mulsa.datasets.record import EpisodeRecord
from services.mulsa.datasets.storage import write_episode
from services.mulsa.history import EpisodeHistory, Tick

STEPS, H, W = 45, 24, 32


def recorded_episode(tmp_path, mic: int) -> None:  # noqa: ANN001
    rng = np.random.default_rng(7)
    episode = plan("packing", ("hard_slanted",), 1, seed=1)[0]
    frames = {s: rng.integers(0, 256, (STEPS, H, W, 3), dtype=np.uint8) for s in STREAMS}
    t = np.arange(STEPS * 4410) / 44100
    audio = np.stack([0.2 * np.sin(2 * np.pi * 440 * t), 0.1 * np.sin(2 * np.pi * (900 + 300 * t) * t)])
    audio = (audio + 0.01 * rng.normal(size=audio.shape)).astype(np.float32)
    table = {"action": rng.integers(0, 27, STEPS).astype(np.int16),
             "pose": rng.normal(size=(STEPS, 6)).astype(np.float32),
             "torques": rng.normal(size=(STEPS, 7)).astype(np.float32),
             "scale_g": np.zeros(STEPS, np.float32), "shear_mm": np.zeros((STEPS, 2), np.float32),
             "time_s": (np.arange(STEPS) / 10).astype(np.float32), "success": np.zeros(STEPS, bool)}
    meta = {**episode.as_dict(), "length": STEPS, "success": False, "seconds": 1.0}
    write_episode(tmp_path, EpisodeRecord(episode, frames, table, audio, meta))
    write_index(tmp_path, [episode.index])


@pytest.mark.parametrize("mic", [0, 1])
def test_history_rebuilds_every_dataset_sample(tmp_path, mic: int) -> None:  # noqa: ANN001
    recorded_episode(tmp_path, mic)
    table = read_table(tmp_path, 0)
    frames = {s: read_frames(tmp_path, s, 0) for s in STREAMS}
    history = EpisodeHistory("packing", mic=mic)
    for t, expected in enumerate(iter_samples(tmp_path, "all")):
        tick = Tick(table=frames["table"][t], tactile=frames["tactile"][t], torques=table["torques"][t],
                    pose=table["pose"][t], wrist=frames["wrist"][t])
        history.add(tick, table["audio"][mic, t * 4410:(t + 1) * 4410])
        got = history.sample()
        assert got["step"] == t
        for key in ("table", "wrist", "tactile", "tactile_first", "torques", "pose"):
            np.testing.assert_array_equal(got[key], expected[key], err_msg=f"{key} at step {t}")
        # the policy's microphone matches to float precision; the other row is never read and stays zero
        np.testing.assert_allclose(got["audio"][mic], expected["audio"][mic], atol=2e-6, err_msg=f"audio at {t}")
        assert not got["audio"][1 - mic].any()

