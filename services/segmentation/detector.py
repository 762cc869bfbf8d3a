"""Backend instances → `Detection` messages: box, pixel centroid and TactEx 3-D centroids per instance."""

from __future__ import annotations

import numpy as np

from schemas.base import Vector3
from schemas.perception import Detection
from services.segmentation.backends import SegmentationBackend
from services.segmentation.centroid import (
    CENTROID_POINTS,
    DEFAULT_CENTROID,
    Pinhole,
    centroid_of,
    inner_points,
    place_of_points,
    to_base,
    top_of_points,
)
from services.segmentation.instances import Instance, box_xyxy


def _vector(p: np.ndarray) -> Vector3:
    return Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def detect(backend: SegmentationBackend, rgb: np.ndarray, depth: np.ndarray, labels: list[str], camera: Pinhole,
           base_T_camera: np.ndarray | None, edge_band_px: int = 5,
           centroid_method: str = DEFAULT_CENTROID) -> list[Detection]:
    """Detections of `labels`, best score first; `centroid_base` is None without extrinsics."""
    return describe(backend.detect(rgb, depth, labels, camera), depth, camera, base_T_camera, edge_band_px,
                    centroid_method)


def describe(instances: list[Instance], depth: np.ndarray, camera: Pinhole, base_T_camera: np.ndarray | None,
             edge_band_px: int = 5, centroid_method: str = DEFAULT_CENTROID) -> list[Detection]:
    """A backend's instances as detections: box, centroids (by `centroid_method`), top and place."""
    centroid_points = CENTROID_POINTS[centroid_method]
    out = []
    for instance in instances:
        inner = inner_points(instance.mask, depth, camera, edge_band_px)  # once: top and place share it
        base_point = top_point = place_point = None
        if inner is None:  # no depth anywhere on the object: a probe cannot be aimed at it
            vs, us = np.nonzero(instance.mask)
            pixel, camera_point = (float(np.median(us)), float(np.median(vs))), None
        else:
            found = centroid_of(*(inner if centroid_points is inner_points
                                  else centroid_points(instance.mask, depth, camera, edge_band_px)))
            pixel, camera_point = found.pixel, _vector(found.camera)
            if base_T_camera is not None:
                base = to_base(inner[2], base_T_camera)
                base_point = _vector(to_base(found.camera, base_T_camera))
                top_point, place_point = _vector(top_of_points(base)), _vector(place_of_points(base))
        out.append(Detection(label=instance.label, score=min(max(instance.score, 0.0), 1.0), mask=instance.mask,
                             box_xyxy=box_xyxy(instance.mask), centroid_px=pixel, centroid_camera=camera_point,
                             centroid_base=base_point, top_base=top_point, place_base=place_point))
    return sorted(out, key=lambda d: -d.score)
