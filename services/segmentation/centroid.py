"""TactEx's centroid (seed §2.3.4): inner mask, per-pixel median depth, median of the inner 3-D points.

1. Inner mask: Canny(100, 200) on the mask finds its outline; the outline is dilated into a band and
   removed, because depth at object edges mixes object and table (and the sensor drops edge pixels).
2. Depth is the per-pixel median over 10 frames (the sensors service's DEPTH_FILTERED does this).
3. The centroid is the coordinate-wise median of the inner mask's back-projected 3-D points, in the
   camera frame (OpenCV axes: x right, y down, z forward), then mapped with base_T_camera.

`top` is where the probe presses: the highest visible part, not the centroid (see its docstring).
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


def inner_points(mask: np.ndarray, depth: np.ndarray, camera: Pinhole,
                 band_px: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(u, v, camera-frame N×3 points) of the inner mask's pixels with depth; None when there are none."""
    vs, us = np.nonzero(inner_mask(mask, band_px) & (depth > 0))
    if len(vs) == 0:
        return None
    points = backproject(us.astype(np.float64), vs.astype(np.float64), depth[vs, us].astype(np.float64), camera)
    return us, vs, points


def centroid(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, band_px: int = 5) -> Centroid | None:
    """The object's 3-D centroid in the camera frame; None when no inner pixel has a depth reading."""
    found = inner_points(mask, depth, camera, band_px)
    if found is None:
        return None
    us, vs, points = found
    return Centroid((float(np.median(us)), float(np.median(vs))), np.median(points, axis=0), len(vs))


def to_base(point_camera: np.ndarray, base_T_camera: np.ndarray) -> np.ndarray:
    """A camera-frame point (3,) or points (N×3) in the base frame."""
    return point_camera @ base_T_camera[:3, :3].T + base_T_camera[:3, 3]


TOP_BAND_M = 0.004  # the top: visible points within this of the object's highest (base-frame z)


def top(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, base_T_camera: np.ndarray,
        band_px: int = 5) -> np.ndarray | None:
    """Where a press from above meets the object square on: the median (x, y) of the inner mask's points
    within TOP_BAND_M of its highest, at that height (the 98th percentile, robust to depth noise), base frame.

    Not the centroid: a camera looking down at a slant sees one side of a fruit, so the median of the
    visible surface sits ~13 mm off the top towards the camera, on a slope. A press there reads hardness
    badly: in the rig a lime read 86 for 69 Shore 00 from 8 mm off the top. None when no inner pixel has depth."""
    found = inner_points(mask, depth, camera, band_px)
    if found is None:
        return None
    base = to_base(found[2], base_T_camera)
    height = float(np.percentile(base[:, 2], 98))
    near = base[base[:, 2] >= height - TOP_BAND_M]
    return np.array([float(np.median(near[:, 0])), float(np.median(near[:, 1])), height])
