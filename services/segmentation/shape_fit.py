"""Fit a model folder's shape prior on rig renders: each object's exact mask with the median depth the
service segments with, measured as `shape_prior.instance_extents` measures a detection."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from services.segmentation.centroid import Pinhole
from services.segmentation.dataset import iter_samples
from services.segmentation.settings import SegmentationSettings
from services.segmentation.shape_prior import ShapePrior, instance_extents
from sim_rig.world import intrinsics_of

EDGE_BAND_PX: int = SegmentationSettings.model_fields["edge_band_px"].default


def measured_extents(data: Path, band_px: int = EDGE_BAND_PX) -> dict[str, list[np.ndarray]]:
    """Extents (mm) of every object in the render folder `data`, per kind; renders without depth are skipped."""
    out: dict[str, list[np.ndarray]] = {}
    for sample in iter_samples(data):
        if sample.depth is None:
            continue
        camera = Pinhole(*intrinsics_of(sample.scene))
        for k, obj in enumerate(sample.scene.objects):
            extents = instance_extents(sample.instances == k + 1, sample.depth, camera, band_px)
            if extents is not None:
                out.setdefault(obj.kind, []).append(extents)
    return out


def fit_shape_prior(data: Path, model_dir: Path) -> dict:
    """Fit on `data`, write `model_dir/shape_prior.json`; returns a summary for the model card."""
    samples = measured_extents(data)
    prior = ShapePrior.fit(samples)
    prior.save(model_dir)
    return {"data": str(data), "objects": {k: len(v) for k, v in sorted(samples.items())},
            "median_extents_mm": {k: [round(float(x), 1) for x in np.median(np.stack(v), axis=0)]
                                  for k, v in sorted(samples.items())}}
