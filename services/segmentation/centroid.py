"""TactEx's centroid (seed §2.3.4): inner mask, per-pixel median depth, median of the inner 3-D points.

1. Inner mask: Canny(100, 200) on the mask finds its outline; the outline is dilated into a band and
   removed, because depth at object edges mixes object and table (and the sensor drops edge pixels).
2. Depth is the per-pixel median over 10 frames (the sensors service's DEPTH_FILTERED does this).
3. The centroid is the coordinate-wise median of the inner mask's back-projected 3-D points, in the
   camera frame (OpenCV axes: x right, y down, z forward), then mapped with base_T_camera.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

CANNY_LOW, CANNY_HIGH = 100, 200


@dataclass(frozen=True)
class Pinhole:
    fx: float
    fy: float
    cx: float
    cy: float


@dataclass(frozen=True)
class Centroid:
    pixel: tuple[float, float]  # (u, v) median of the inner mask's pixels with depth
    camera: np.ndarray  # (3,) metres, camera frame
    points: int  # inner-mask pixels with valid depth the median was taken over


def inner_mask(mask: np.ndarray, band_px: int = 5) -> np.ndarray:
    """The mask minus a band of `band_px` (dilation kernel size) around its Canny outline.

    A mask too small to keep anything after the band falls back to the mask itself: a tiny object still
    gets a centroid, from all its pixels.
    """
    edges = cv2.Canny(mask.astype(np.uint8) * 255, CANNY_LOW, CANNY_HIGH)
    band = cv2.dilate(edges, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (band_px, band_px))) > 0
    inner = mask & ~band
    return inner if inner.any() else mask.copy()


def backproject(us: np.ndarray, vs: np.ndarray, z: np.ndarray, camera: Pinhole) -> np.ndarray:
    """Pixels (u, v) with depth z along the optical axis → N×3 camera-frame points."""
    return np.stack([(us - camera.cx) * z / camera.fx, (vs - camera.cy) * z / camera.fy, z], axis=1)


def centroid(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, band_px: int = 5) -> Centroid | None:
    """The object's 3-D centroid in the camera frame; None when no inner pixel has a depth reading."""
    inner = inner_mask(mask, band_px)
    vs, us = np.nonzero(inner & (depth > 0))
    if len(vs) == 0:
        return None
    points = backproject(us.astype(np.float64), vs.astype(np.float64), depth[vs, us].astype(np.float64), camera)
    return Centroid((float(np.median(us)), float(np.median(vs))), np.median(points, axis=0), len(vs))


def to_base(point_camera: np.ndarray, base_T_camera: np.ndarray) -> np.ndarray:
    return base_T_camera[:3, :3] @ point_camera + base_T_camera[:3, 3]
