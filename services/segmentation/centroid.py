"""TactEx's centroid (seed §2.3.4): inner mask, per-pixel median depth, median of the inner 3-D points.

1. Inner mask: Canny(100, 200) on the mask finds its outline; the outline is dilated into a band and
   removed, because depth at object edges mixes object and table (and the sensor drops edge pixels).
2. Depth is the per-pixel median over 10 frames (the sensors service's DEPTH_FILTERED does this).
3. The centroid is the coordinate-wise median of the inner mask's back-projected 3-D points, in the
   camera frame (OpenCV axes: x right, y down, z forward), then mapped with base_T_camera.

The default centroid (`band_filled_points`) keeps step 1's distrust of edge depth but not its dropping of
edge pixels: the band's pixels stay in the median with the depth of the nearest inner pixel. `CENTROID_POINTS`
names both; `tactex` is the seed's method as written.

`top` is where the probe presses: the highest visible part, not the centroid (see its docstring); `place` is
where the answer says the object is (the top, or a long object's middle).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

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


def band_filled_points(mask: np.ndarray, depth: np.ndarray, camera: Pinhole,
                       band_px: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(u, v, camera-frame N×3 points) of *every* pixel of `mask`: the edge band's pixels, and any without a
    reading, take the depth of the nearest inner pixel with one. None when no inner pixel has depth.

    Why not drop the band, as TactEx does: dropping changes which part of the object the median is taken over.
    A carrot's tapered tip is all band, so the median slides 4–6 mm towards the thick end; a round fruit loses
    its low rim, so the median rises ~1.6 mm. On the segmentation benchmark's 60 held-out scenes with exact
    masks (rows `oracle` and `oracle/tactex`), the error against the visible-surface centroid drops from 1.87 mm
    mean (carrots 5.54) to 0.32 (carrots 0.62)."""
    inner = inner_mask(mask, band_px) & (depth > 0)
    if not inner.any():
        return None
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    window = np.s_[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]  # the inner pixels all lie in the mask's box
    _, (near_v, near_u) = ndimage.distance_transform_edt(~inner[window], return_indices=True)
    vs, us = np.nonzero(mask[window])
    z = depth[window][near_v[vs, us], near_u[vs, us]].astype(np.float64)
    us, vs = us + cols[0], vs + rows[0]
    return us, vs, backproject(us.astype(np.float64), vs.astype(np.float64), z, camera)


CentroidPoints = Callable[[np.ndarray, np.ndarray, Pinhole, int], "tuple[np.ndarray, np.ndarray, np.ndarray] | None"]
CENTROID_POINTS: dict[str, CentroidPoints] = {"band_filled": band_filled_points, "tactex": inner_points}
DEFAULT_CENTROID = "band_filled"


def centroid(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, band_px: int = 5,
             method: str = DEFAULT_CENTROID) -> Centroid | None:
    """The object's 3-D centroid in the camera frame by `method` (a `CENTROID_POINTS` name); None when no
    inner pixel has a depth reading."""
    found = CENTROID_POINTS[method](mask, depth, camera, band_px)
    return None if found is None else centroid_of(*found)


def centroid_of(us: np.ndarray, vs: np.ndarray, points: np.ndarray) -> Centroid:
    """The centroid of a `CENTROID_POINTS` output (pixel medians, coordinate-wise median of the points)."""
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
    base = _base_points(mask, depth, camera, base_T_camera, band_px)
    return None if base is None else top_of_points(base)


def _base_points(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, base_T_camera: np.ndarray,
                 band_px: int) -> np.ndarray | None:
    found = inner_points(mask, depth, camera, band_px)
    return None if found is None else to_base(found[2], base_T_camera)


def top_of_points(base: np.ndarray) -> np.ndarray:
    """`top` of the inner points already in the base frame (N×3)."""
    height = float(np.percentile(base[:, 2], 98))
    near = base[base[:, 2] >= height - TOP_BAND_M]
    return np.array([float(np.median(near[:, 0])), float(np.median(near[:, 1])), height])


# Visible length over width (1st–99th percentile along and across the principal axis on the table) from which
# an object counts as long. Measured on 30 held-out scenes (116 objects): carrot 6.5–7.2, banana 4.6–5.5, corn
# and zucchini ~5; every other kind 1.2–2.5 (a lying lemon, mango or strawberry included).
LONG_RATIO = 3.0
EXTENT_PERCENTILES = (1, 99)


def _extent(points_xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Middle of the points' extent along and across their principal axis, and the extent's length / width."""
    mean = points_xy.mean(axis=0)
    axes = np.linalg.svd(points_xy - mean, full_matrices=False)[2]
    along = (points_xy - mean) @ axes.T
    lo, hi = np.percentile(along, EXTENT_PERCENTILES, axis=0)
    size = hi - lo
    return mean + ((lo + hi) / 2) @ axes, float(size[0] / max(size[1], 1e-9))


def place(mask: np.ndarray, depth: np.ndarray, camera: Pinhole, base_T_camera: np.ndarray,
          band_px: int = 5) -> np.ndarray | None:
    """Where the object is (base frame), for the answer: its top (`top`), except on a long object, whose top
    can lie at one end (a carrot's ridge peaks at its thick end, ~50 mm from its middle): there, the middle of
    its visible extent along its long axis, at the visible surface's median height. Over the segmentation
    benchmark's 225 held-out objects this lies 3.2 mm (mean) from the object's origin, the top 4.9 and the
    centroid 12.5. None when no inner pixel has depth."""
    base = _base_points(mask, depth, camera, base_T_camera, band_px)
    return None if base is None else place_of_points(base)


def place_of_points(base: np.ndarray) -> np.ndarray:
    """`place` of the inner points already in the base frame (N×3)."""
    middle, ratio = _extent(base[:, :2])
    if ratio < LONG_RATIO:
        return top_of_points(base)
    return np.array([float(middle[0]), float(middle[1]), float(np.median(base[:, 2]))])
