"""Instance labels from colour and size together.

The dense segmenter names a blob by its pixels' class votes: colour and local texture. Some kinds share a
colour and differ only in size and shape — an unripe tomato and an unripe lemon are the same green, but the
lemon is 70–85 mm long and the tomato round. A `ShapePrior` holds, per class, the spread of the visible
surface's three principal extents (mm, from the median depth), fit on training renders with exact masks.
`relabel` weighs each candidate class's colour probability by how well the blob's extents fit that class.

Shape only chooses among the classes colour already finds plausible (mean probability ≥ `min_colour`), so a
blob whose size fits no class (two touching fruit read as one) keeps its colour label, and a kind the
network does not see in the blob is never invented.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from services.segmentation.centroid import Pinhole, inner_points
from services.segmentation.instances import Instance

SHAPE_PRIOR = "shape_prior.json"  # beside weights.pt and card.json in a model folder
EXTENT_PERCENTILES = (2, 98)  # robust to depth noise at the rim
MIN_POINTS = 30
# A blob farther than this (squared Mahalanobis distance; χ² with 3 degrees of freedom at p = 0.001) from
# every candidate class fits none of them: two touching fruit read as one blob, say. Shape then has no say.
OUTLIER_DISTANCE2 = 16.3
# A region cut from a blob along the classes (split.split_minority) is named by size among the classes with at
# least this colour probability: a small lying strawberry beside an orange read as apple and pepper (0.51 and
# 0.43), strawberry 0.01, yet only a strawberry is its size (squared distance 0.5; every other class > 100).
REGION_MIN_COLOUR = 0.005
SIGMA_FLOOR = 0.03  # log-extent: no class is trusted closer than ±3 % (calibration and depth error)


def extents_mm(points: np.ndarray) -> np.ndarray | None:
    """The three principal extents (longest first, mm) of N×3 camera-frame points (m); None for too few points.

    Rotation-invariant: the same object gives the same extents wherever the camera stands, apart from which
    part of it is visible."""
    if len(points) < MIN_POINTS:
        return None
    centred = points - points.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]
    lo, hi = np.percentile(centred @ axes.T, EXTENT_PERCENTILES, axis=0)
    return np.maximum((hi - lo) * 1000.0, 1.0)


def instance_extents(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, band_px: int = 5) -> np.ndarray | None:
    """`extents_mm` of the instance's inner-mask points with depth (the edge band's mixed depth left out)."""
    found = inner_points(mask, depth, camera, band_px)
    return None if found is None else extents_mm(found[2])


@dataclass(frozen=True)
class ShapePrior:
    """Per class: mean and covariance of log(extents in mm). A full covariance, because size moves the three
    extents together: a small tomato is as round as a large one, and the roundness is what tells it from a
    lemon (a diagonal fit took a 47 mm tomato for a short lemon)."""

    mean: dict[str, tuple[float, ...]]
    cov: dict[str, tuple[tuple[float, ...], ...]]
    min_colour: float = 0.05

    @classmethod
    def fit(cls, samples: dict[str, list[np.ndarray]], min_samples: int = 10) -> ShapePrior:
        """From measured extents per class; classes with fewer than `min_samples` are left out (no opinion)."""
        mean, cov = {}, {}
        for label, rows in sorted(samples.items()):
            if len(rows) < min_samples:
                continue
            logs = np.log(np.stack(rows))
            spread = np.cov(logs, rowvar=False) + SIGMA_FLOOR**2 * np.eye(logs.shape[1])
            mean[label] = tuple(float(v) for v in logs.mean(axis=0))
            cov[label] = tuple(tuple(float(v) for v in row) for row in spread)
        return cls(mean, cov)

    def distance2(self, label: str, extents: np.ndarray) -> float:
        """Squared Mahalanobis distance of log(extents) from `label`'s mean (a class the prior knows)."""
        offset = np.log(extents) - np.array(self.mean[label])
        return float(offset @ np.linalg.solve(np.array(self.cov[label]), offset))

    def log_likelihood(self, label: str, extents: np.ndarray) -> float | None:
        """Gaussian log-density of log(extents) under `label`; None for a class the prior has no data on."""
        if label not in self.mean:
            return None
        return -0.5 * self.distance2(label, extents) - 0.5 * float(np.linalg.slogdet(np.array(self.cov[label]))[1])

    def save(self, folder: Path) -> None:
        (folder / SHAPE_PRIOR).write_text(json.dumps({"mean": self.mean, "cov": self.cov,
                                                      "min_colour": self.min_colour}, indent=2) + "\n")

    @classmethod
    def load(cls, folder: Path) -> ShapePrior | None:
        """The folder's prior, or None when it has none (the backend then names blobs by colour alone)."""
        path = folder / SHAPE_PRIOR
        if not path.is_file():
            return None
        data = json.loads(path.read_text())
        return cls({k: tuple(v) for k, v in data["mean"].items()},
                   {k: tuple(tuple(row) for row in v) for k, v in data["cov"].items()},
                   float(data.get("min_colour", 0.05)))


def _known_candidates(instance: Instance, prior: ShapePrior) -> list[str]:
    """The classes colour finds plausible for the instance and the prior has a size for."""
    scores = instance.class_scores or {}
    return [label for label, p in scores.items() if p >= prior.min_colour and label in prior.mean]


def fits_none(instance: Instance, extents: np.ndarray | None, prior: ShapePrior) -> bool:
    """True when the blob's size fits none of the candidate classes the prior knows (two touching fruit read
    as one blob, say); False without extents or known candidates."""
    known = _known_candidates(instance, prior)
    return extents is not None and bool(known) and min(prior.distance2(k, extents) for k in known) > OUTLIER_DISTANCE2


def relabel(instance: Instance, extents: np.ndarray | None, prior: ShapePrior) -> Instance:
    """The instance with the label that best explains its colour and size, scored by that label's posterior
    over the candidates. Unchanged without class probabilities or extents, with fewer than two candidates the prior
    knows, when the colour vote's class has no size on record, or when the blob's size fits no candidate."""
    if instance.class_scores is None or extents is None:
        return instance
    known = _known_candidates(instance, prior)
    if len(known) < 2 or instance.label not in known or fits_none(instance, extents, prior):
        return instance
    return _most_probable(instance, extents, prior, known)


def name_by_size(instance: Instance, extents: np.ndarray | None, prior: ShapePrior,
                 min_colour: float = REGION_MIN_COLOUR) -> Instance | None:
    """The instance named by the class that best explains its colour and size among the classes with at
    least `min_colour` whose size it fits (within `OUTLIER_DISTANCE2`); None when it fits none of them."""
    if instance.class_scores is None or extents is None:
        return None
    fitting = [k for k, p in instance.class_scores.items()
               if p >= min_colour and k in prior.mean and prior.distance2(k, extents) <= OUTLIER_DISTANCE2]
    if not fitting:
        return None
    return _most_probable(instance, extents, prior, fitting)


def _most_probable(instance: Instance, extents: np.ndarray, prior: ShapePrior, candidates: list[str]) -> Instance:
    """The instance named by the candidate of highest colour probability × size likelihood, scored by its
    posterior over the candidates."""
    scores = instance.class_scores or {}
    logits = np.array([np.log(scores[k]) + prior.log_likelihood(k, extents) for k in candidates])
    posterior = np.exp(logits - logits.max())
    posterior /= posterior.sum()
    best = int(posterior.argmax())
    return replace(instance, label=candidates[best], score=float(posterior[best]))
