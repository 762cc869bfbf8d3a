"""Model input: difference frames against the first contact frame (TactEx's C2−C1, C8−C1, ...)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np


def difference_frames(reference: np.ndarray, frames: np.ndarray, picks: Sequence[int] = (1, 7),
                      against: Literal["first", "reference"] = "first") -> np.ndarray:
    """len(picks)×H×W×3 float32: frames[k] − frames[0] for k in `picks` (0-based into the 8 contact
    frames, so (1, 7) is C2−C1, C8−C1 and (1, 3, 5, 7) adds C4−C1, C6−C1), in grey levels (−255…255).

    Differences against C1 rather than the unloaded reference cancel the sensor's static look, which
    is what lets a model trained on setup A transfer to setup B. `against="reference"` subtracts the
    unloaded frame instead (Yuan et al.'s variant).
    """
    frames = np.asarray(frames)
    if frames.ndim != 4 or frames.shape[-1] != 3:
        raise ValueError(f"frames must be N×H×W×3, got {frames.shape}")
    if np.asarray(reference).shape != frames.shape[1:]:
        raise ValueError(f"reference {np.asarray(reference).shape} does not match frames {frames.shape[1:]}")
    if not picks or any(not 0 < k < len(frames) for k in picks):
        raise ValueError(f"picks must index frames 1..{len(frames) - 1}, got {tuple(picks)}")
    base = (frames[0] if against == "first" else np.asarray(reference)).astype(np.float32)
    return np.stack([frames[k].astype(np.float32) - base for k in picks])
