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
(its parquet table, its PNGs, its audio resampled 44.1 → 16 kHz) and then sliced per step.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from services.mulsa.datasets.index import read_episodes
from services.mulsa.datasets.layout import STREAMS
from services.mulsa.datasets.storage import read_episode_table, read_frames, read_table
from services.mulsa.policy.audio import RECORD_RATE, SAMPLE_RATE, to_policy_rate

HISTORY = 6
FRAME_SKIP = 5  # 0.5 s between history frames at 10 Hz
AUDIO_SECONDS = 3.0
SPLITS = ("train", "val", "all")


def history_indices(t: int) -> np.ndarray:
    """Frame indices t−25, t−20, …, t, clipped to frame 0 before the episode began."""
    return np.maximum(t - FRAME_SKIP * np.arange(HISTORY - 1, -1, -1), 0)


RESAMPLE_BLOCK = 441  # 441 samples at 44.1 kHz are exactly 160 at 16 kHz
MARGIN_S = 0.2  # resampled beyond the window, so the filter's start-up stays outside it


def recent_audio(raw: np.ndarray, end: int) -> np.ndarray:
    """(C, n) at 44.1 kHz → (C, 48000) at 16 kHz: the 3 s ending at raw sample `end`, zero-padded before the
    start. Resampled from the audio up to `end` only — what the closed loop has at that step — so the
    (non-causal) resampling filter never sees the future and training and control get the same samples."""
    keep = int((AUDIO_SECONDS + MARGIN_S) * RECORD_RATE) // RESAMPLE_BLOCK * RESAMPLE_BLOCK
    start = max(end - keep, 0) // RESAMPLE_BLOCK * RESAMPLE_BLOCK
    segment = to_policy_rate(raw[..., start:end])
    n = int(AUDIO_SECONDS * SAMPLE_RATE)
    out = np.zeros((raw.shape[0], n), np.float32)
    k = min(n, segment.shape[-1])
    if k:
        out[:, n - k:] = segment[:, segment.shape[-1] - k:]
    return out


def iter_samples(root: Path | str, split: str = "train") -> Iterator[dict[str, np.ndarray | int | str]]:
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
    root = Path(root)
    for meta in read_episodes(root):
        if split != "all" and meta["split"] != split:
            continue
        table = read_table(root, meta["index"])
        frames = {s: read_frames(root, s, meta["index"]) for s in STREAMS}
        steps = len(table["action"])
        step_in = table["audio"].shape[1] // steps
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
                "audio": recent_audio(table["audio"], (t + 1) * step_in),
                "torques": table["torques"][idx].astype(np.float32),
                "pose": table["pose"][t].astype(np.float32),
                "action": int(table["action"][t]),
            }


def split_actions(root: Path | str, split: str = "train") -> np.ndarray:
    """The action labels of every step of SPLIT, in `iter_samples` order, without decoding any frame."""
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
    root = Path(root)
    labels = [read_episode_table(root, meta["index"]).column("action").to_numpy()
              for meta in read_episodes(root) if split == "all" or meta["split"] == split]
    return np.concatenate(labels).astype(np.int64) if labels else np.zeros(0, np.int64)
