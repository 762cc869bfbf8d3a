"""Per-pixel classes → object instances: connected components of the foreground, one label each.

Objects in rig scenes do not overlap, so a connected blob of non-background pixels is one object, unless two
touch (the dense backend then splits the blob, `split.py`).
Components are taken over the foreground rather than per class: a fruit with a few pixels of the wrong
class would otherwise split into two detections; its label is the class most of its pixels carry, and
its score the mean probability of that class over the blob (a softmax of the blob's logits only). The
blob's mean probability of every class is kept too, for `shape_prior.relabel`.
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
    class_scores: dict[str, float] | None = None  # mean probability of each non-background class over the blob


def instances(classes: np.ndarray, logits: np.ndarray | None, names: list[str], min_area_px: int = 30,
              background: int = 0) -> list[Instance]:
    """Instances from a class map (H×W ints into `names`) and optional C×H×W class logits (no logits: score 1)."""
    foreground = (classes != background).astype(np.uint8)
    count, components, stats, _ = cv2.connectedComponentsWithStats(foreground, connectivity=8)
    return [instance_of(components == index, classes, logits, names, background) for index in range(1, count)
            if stats[index, cv2.CC_STAT_AREA] >= min_area_px]  # smaller: specks, not objects a probe could touch


def instance_of(mask: np.ndarray, classes: np.ndarray, logits: np.ndarray | None, names: list[str],
                background: int = 0) -> Instance:
    """The instance `mask` covers: its pixels' majority class, that class's mean probability, every class's."""
    votes = np.bincount(classes[mask].ravel(), minlength=len(names))
    votes[background] = 0
    label = int(votes.argmax())
    if logits is None:
        return Instance(names[label], 1.0, mask)
    probabilities = _mean_probabilities(logits[:, mask])
    scores = {name: float(p) for c, (name, p) in enumerate(zip(names, probabilities, strict=True)) if c != background}
    return Instance(names[label], float(probabilities[label]), mask, scores)


def _mean_probabilities(logits: np.ndarray) -> np.ndarray:
    """Mean softmax probability of each class (C,) over C×N pixel logits."""
    logits = logits.astype(np.float64)  # float32 means over ~10⁴ pixels drift in the 6th digit
    shifted = np.exp(logits - logits.max(axis=0, keepdims=True))
    return (shifted / shifted.sum(axis=0)).mean(axis=1)


def box_xyxy(mask: np.ndarray) -> tuple[float, float, float, float]:
    vs, us = np.nonzero(mask)
    return float(us.min()), float(vs.min()), float(us.max() + 1), float(vs.max() + 1)
