"""The sample contract between the MULSA demonstration datasets and the MULSA policy.

`iter_samples(root, split)` yields one dict per control step t of every episode of the split:

    task "packing" | "pouring", episode int, step int,
    table, wrist, tactile  uint8 (6, H, W, 3)   frames t−25, t−20, …, t (every 0.5 s), padded with frame 0
    tactile_first          uint8 (H, W, 3)      the episode's first tactile frame
    audio                  float32 (2, 48000)   the last 3 s at 16 kHz, [gripper mic, base/cup mic],
                                                zero-padded before the episode started
    torques                float32 (6, 7)       joint torques at the 6 frame times
    pose                   float32 (6,)         TCP x, y, z, roll, pitch, yaw at t
    action                 int                  packing 9·ix+3·iy+iz, pouring 3·ix+iφ

H × W is what the dataset stores (96 × 128 by default, in meta/info.json). An episode is decoded once
(its PNGs, its audio resampled 44.1 → 16 kHz) and then sliced per step.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from services.mulsa.datasets.storage import STREAMS, read_episodes, read_frames, read_table
from sim_rig.audio.features import resample

HISTORY = 6
FRAME_SKIP = 5  # 0.5 s between history frames at 10 Hz
RECORD_RATE = 44100
SAMPLE_RATE = 16000
AUDIO_SECONDS = 3.0
SPLITS = ("train", "val", "all")


def history_indices(t: int) -> np.ndarray:
    """Frame indices t−25, t−20, …, t, clipped to frame 0 before the episode began."""
    return np.maximum(t - FRAME_SKIP * np.arange(HISTORY - 1, -1, -1), 0)


def audio_window(audio16: np.ndarray, t: int, step_samples: int) -> np.ndarray:
    """The 3 s ending with control step t (its end is sample (t+1)·step), zero-padded at the front."""
    n = int(AUDIO_SECONDS * SAMPLE_RATE)
    end = (t + 1) * step_samples
    start = end - n
    out = np.zeros((audio16.shape[0], n), np.float32)
    lo = max(start, 0)
    out[:, lo - start:] = audio16[:, lo:end]
    return out


def iter_samples(root: Path | str, split: str = "train") -> Iterator[dict[str, np.ndarray | int | str]]:
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
    root = Path(root)
    for meta in read_episodes(root):
        if split != "all" and meta["split"] != split:
            continue
        stem = f"episode_{meta['index']:06d}"
        table = read_table(root, stem)
        frames = {s: read_frames(root, s, stem) for s in STREAMS}
        steps = len(table["action"])
        step_in = table["audio"].shape[1] // steps
        step_out = int(round(step_in * SAMPLE_RATE / RECORD_RATE))
        audio16 = np.stack([resample(ch, RECORD_RATE, SAMPLE_RATE) for ch in table["audio"]]).astype(np.float32)
        for t in range(steps):
            idx = history_indices(t)
            yield {
                "task": str(meta["task"]),
                "episode": int(meta["index"]),
                "step": t,
                "table": frames["table"][idx],
                "wrist": frames["wrist"][idx],
                "tactile": frames["tactile"][idx],
                "tactile_first": frames["tactile"][0],
                "audio": audio_window(audio16, t, step_out),
                "torques": table["torques"][idx].astype(np.float32),
                "pose": table["pose"][t].astype(np.float32),
                "action": int(table["action"][t]),
            }
