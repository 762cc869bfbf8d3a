"""Segmentation and centroid metrics: IoU of masks and of class maps."""

from __future__ import annotations

import numpy as np


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 0.0


def class_iou(predicted: np.ndarray, truth: np.ndarray, n_classes: int) -> dict[int, float]:
    """IoU per class present in the truth or the prediction (class maps of the same shape)."""
    out = {}
    for c in range(n_classes):
        p, t = predicted == c, truth == c
        if p.any() or t.any():
            out[c] = mask_iou(p, t)
    return out
