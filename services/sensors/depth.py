"""Temporal depth filtering: the per-pixel median of the last N frames, invalid (zero) pixels left out."""

from __future__ import annotations

import numpy as np


def median_depth(frames: list[np.ndarray]) -> np.ndarray:
    """Per-pixel median over frames (each H×W metres, 0 = invalid) of the valid samples; 0 where none is.

    Sort-based rather than `np.nanmedian`: several times faster on 10×720×1280 and exactly the same.
    """
    stack = np.stack(frames).astype(np.float32)
    valid = stack > 0
    stack[~valid] = np.nan  # NaN sorts last, so the valid samples come first at every pixel
    stack.sort(axis=0)
    count = valid.sum(axis=0)
    lo = np.clip((count - 1) // 2, 0, None)[None]
    hi = np.clip(count // 2, 0, len(frames) - 1)[None]
    median = 0.5 * (np.take_along_axis(stack, lo, 0)[0] + np.take_along_axis(stack, hi, 0)[0])
    return np.where(count > 0, median, np.float32(0)).astype(np.float32)
