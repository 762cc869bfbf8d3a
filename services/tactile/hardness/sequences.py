"""Press → model input: difference frames against C1, resized to the model's input size, as uint8.

The encoding `128 + (Ck − C1)` (clipped to 0…255) keeps one grey level of resolution in one byte, so
the training cache and the predictor build bit-identical inputs; as a tensor it reads `0.5 + diff/255`
(MULSA's "frame − first + 0.5"), then ImageNet normalisation.
"""

from __future__ import annotations

import cv2
import numpy as np
import torch

from services.tactile.datasets import difference_frames

PRESS_FRAMES = 8  # C1..C8
PICKS: dict[int, tuple[int, ...]] = {2: (1, 7), 4: (1, 3, 5, 7)}  # [C2, C8] − C1 or [C2, C4, C6, C8] − C1
IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)
ENCODING_VERSION = 1  # bump when encode_sequence changes: invalidates cached tensors


def picks_for(frames: int) -> tuple[int, ...]:
    if frames not in PICKS:
        raise ValueError(f"frames must be one of {sorted(PICKS)}, got {frames}")
    return PICKS[frames]


def encode_sequence(reference: np.ndarray, frames: np.ndarray, picks: tuple[int, ...], size: int) -> np.ndarray:
    """T×size×size×3 uint8: 128 + (frames[k] − frames[0]) for k in picks, area-resized from any H=W."""
    diffs = difference_frames(reference, frames, picks=picks)
    if diffs.shape[1] != size or diffs.shape[2] != size:
        diffs = np.stack([cv2.resize(d, (size, size), interpolation=cv2.INTER_AREA) for d in diffs])
    return np.clip(np.rint(diffs) + 128.0, 0, 255).astype(np.uint8)


def to_unit_tensor(batch: np.ndarray | torch.Tensor) -> torch.Tensor:
    """B×T×H×W×3 uint8 → B×T×3×H×W float32 in [0, 1] (what augmentation works on)."""
    if not isinstance(batch, torch.Tensor):
        batch = np.asarray(batch)
        x = torch.from_numpy(batch if batch.flags.writeable else batch.copy())  # memory-mapped caches are read-only
    else:
        x = batch
    return x.permute(0, 1, 4, 2, 3).float().div_(255.0)


def with_mirror(x: torch.Tensor, on: bool = True) -> torch.Tensor:
    """B×T×3×H×W → 2B×…: the presses, then their left-right mirrors (see `mirror_mean`); `x` when not `on`."""
    return torch.cat([x, x.flip(-1)]) if on else x


def mirror_mean(y: torch.Tensor, on: bool = True) -> torch.Tensor:
    """(…, 2B) outputs of `with_mirror` inputs → (…, B): each press's mean with its mirror; `y` when not `on`.

    A model trained on left-right flipped presses (Augmentation.hflip) should read a press and its mirror
    alike, yet one fine-tuned on the rig differed by 3–5 Shore 00 (sd) between the two; their mean is steadier (e.g.
    fruit-ripeness RMSE 5.39 → 4.87, `services/tactile/hardness/README.md`)."""
    return y.unflatten(-1, (2, y.shape[-1] // 2)).mean(-2) if on else y


def normalize(x: torch.Tensor) -> torch.Tensor:
    """ImageNet normalisation of B×T×3×H×W in [0, 1]."""
    mean = torch.tensor(IMAGENET_MEAN, dtype=x.dtype).view(1, 1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD, dtype=x.dtype).view(1, 1, 3, 1, 1)
    return (x - mean) / std
