"""Per-pixel classes → object instances: connected components of the foreground, one label each.

Objects in rig scenes do not overlap, so a connected blob of non-background pixels is one object.
Components are taken over the foreground rather than per class: a fruit with a few pixels of the wrong
class would otherwise split into two detections; its label is the class most of its pixels carry, and
its score the mean probability of that class over the blob (a softmax of the blob's logits only).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class Instance:
    label: str
    score: float
    mask: np.ndarray  # H×W bool


def instances(classes: np.ndarray, logits: np.ndarray | None, names: list[str], min_area_px: int = 30,
              background: int = 0) -> list[Instance]:
    """Instances from a class map (H×W ints into `names`) and optional C×H×W class logits (no logits: score 1)."""
    foreground = (classes != background).astype(np.uint8)
    count, components, stats, _ = cv2.connectedComponentsWithStats(foreground, connectivity=8)
    out = []
    for index in range(1, count):
        if stats[index, cv2.CC_STAT_AREA] < min_area_px:
            continue  # specks: not an object a probe could touch
        mask = components == index
        votes = np.bincount(classes[mask].ravel(), minlength=len(names))
        votes[background] = 0
        label = int(votes.argmax())
        score = _mean_probability(logits[:, mask], label) if logits is not None else 1.0
        out.append(Instance(names[label], score, mask))
    return out


def _mean_probability(logits: np.ndarray, label: int) -> float:
    """Mean softmax probability of `label` over C×N pixel logits."""
    shifted = np.exp(logits - logits.max(axis=0, keepdims=True))
    return float((shifted[label] / shifted.sum(axis=0)).mean())


def box_xyxy(mask: np.ndarray) -> tuple[float, float, float, float]:
    vs, us = np.nonzero(mask)
    return float(us.min()), float(vs.min()), float(us.max() + 1), float(vs.max() + 1)
