"""Where the tactile pad meets the world: the object surface in front of the gel, by ray casting.

`GapSensor.gap_mm(data, origin, rotation)` returns, for a grid over the pad's sensing area, the
distance along the pad's +z axis from the undeformed gel surface to the first surface in front of it
(mm; negative = the object has passed the gel plane; +inf = nothing within range). The GelSight
simulation (sim_rig.tactile) turns that map into an image.

Rays start from one point far behind the pad (`mj_multiRay` casts from a single point), which makes
them parallel to within ~1°; the lateral error at the few-mm gaps that matter is well under a pixel.
"""

from __future__ import annotations

import mujoco
import numpy as np

BEHIND_M = 0.5  # virtual ray origin behind the gel plane
RANGE_M = 0.02  # only surfaces this close in front of the gel matter
OBJECT_GROUP = 0  # geoms of the world the pad can touch (objects, table); the arm lives in other groups


class GapSensor:
    def __init__(self, model: mujoco.MjModel, area_mm: tuple[float, float] = (18.6, 14.3),
                 shape: tuple[int, int] = (120, 160), exclude_body: int = -1) -> None:
        """`area_mm` is (width, height) of the sensing area; `shape` is (rows, cols) of the grid."""
        self.model, self.shape, self.exclude_body = model, shape, exclude_body
        rows, cols = shape
        x = (np.arange(cols) + 0.5) / cols * area_mm[0] / 1000 - area_mm[0] / 2000
        y = (np.arange(rows) + 0.5) / rows * area_mm[1] / 1000 - area_mm[1] / 2000
        xx, yy = np.meshgrid(x, y)
        # Directions from the virtual origin (0, 0, −BEHIND) through each grid point on the gel plane.
        local = np.stack([xx, yy, np.full_like(xx, BEHIND_M)], axis=-1).reshape(-1, 3)
        self._norm = np.linalg.norm(local, axis=1)
        self._local_dirs = local / self._norm[:, None]
        self._cos = self._local_dirs[:, 2]
        self._geomgroup = np.zeros(6, np.uint8)
        self._geomgroup[OBJECT_GROUP] = 1
        n = local.shape[0]
        self._geomid = np.empty(n, np.int32)
        self._dist = np.empty(n, np.float64)

    def gap_mm(self, data: mujoco.MjData, origin: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """`origin`: gel-surface centre in the world (m); `rotation`: 3×3 pad frame, +z = press direction."""
        start = origin - rotation[:, 2] * BEHIND_M
        vec = (self._local_dirs @ rotation.T).ravel()
        mujoco.mj_multiRay(self.model, data, start, vec, self._geomgroup, True, self.exclude_body,
                           self._geomid, self._dist, None, len(self._dist), BEHIND_M + RANGE_M)
        along_axis = self._dist * self._cos - BEHIND_M  # distance past the gel plane along +z
        # cutoff culls by bounding volume only (planes always pass): drop far hits here
        hit = (self._geomid >= 0) & (self._dist <= BEHIND_M + RANGE_M)
        gap = np.where(hit, along_axis, np.inf)
        return (gap * 1000.0).reshape(self.shape)

    def touched_geoms(self) -> set[int]:
        """Geoms hit by the last `gap_mm` call."""
        return set(np.unique(self._geomid[self._geomid >= 0]).tolist())

    def geom_at_min(self) -> int:
        """The geom nearest the gel (deepest in) at the last `gap_mm` call; −1 if none was hit."""
        hit = self._geomid >= 0
        if not hit.any():
            return -1
        along = np.where(hit, self._dist * self._cos, np.inf)
        return int(self._geomid[int(np.argmin(along))])
