"""One frame through the dense segmenter: class map and per-pixel class logits."""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional

from services.segmentation.model import UNet

# The depth plane: metres around the rig camera's working distance, in units that make a 10 mm step 0.1.
DEPTH_CENTRE_M, DEPTH_SCALE_M = 0.6, 0.1


class MissingDepth(ValueError):
    """An RGB-D model was given no depth frame."""


def depth_plane(depth: np.ndarray) -> np.ndarray:
    """H×W metres (0 or non-finite = no reading) → H×W float32 input plane; no reading maps to 0."""
    depth = np.asarray(depth, np.float32)
    valid = np.isfinite(depth) & (depth > 0)
    return np.where(valid, (depth - DEPTH_CENTRE_M) / DEPTH_SCALE_M, 0.0).astype(np.float32)


def to_input(rgb: np.ndarray, depth: np.ndarray | None = None) -> torch.Tensor:
    """H×W×3 uint8 → 1×3×H×W float in [0, 1]; with `depth` (H×W metres) 1×4×H×W, the depth plane last."""
    x = torch.from_numpy(rgb).permute(2, 0, 1)[None].float().div_(255.0)
    if depth is None:
        return x
    return torch.cat([x, torch.from_numpy(depth_plane(depth))[None, None]], dim=1)


def argmax_planes(scores: np.ndarray) -> np.ndarray:
    """Index of the largest of C planes per pixel (C×H×W → H×W uint8, first wins ties).

    A running maximum over the planes: torch's and numpy's argmax over the leading axis of a 19×480×640
    array take 60 and 16 ms on one core, this 4 ms."""
    best = scores[0].copy()
    index = np.zeros(best.shape, np.uint8)
    for c in range(1, scores.shape[0]):
        higher = scores[c] > best
        index[higher] = c
        np.maximum(best, scores[c], out=best)
    return index


@torch.no_grad()
def predict_classes(network: UNet, rgb: np.ndarray, depth: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Class map (H×W uint8) and per-pixel logits (C×H×W float32) of one frame; pads to the network stride.
    `depth` (H×W metres, aligned to `rgb`) is read only by an RGB-D network, which needs it.

    Logits, not probabilities: only an instance's own pixels need a softmax (`instances`), which spares one
    over the whole frame."""
    h, w = rgb.shape[:2]
    stride = network.stride
    ph, pw = -h % stride, -w % stride
    if network.config.depth and depth is None:
        raise MissingDepth("this segmentation model reads RGB-D frames: pass the depth frame")
    x = to_input(rgb, depth if network.config.depth else None)
    if ph or pw:
        x = functional.pad(x, (0, pw, 0, ph), mode="replicate")
    logits = network(x)[0, :, :h, :w].contiguous().numpy()
    return argmax_planes(logits), logits
