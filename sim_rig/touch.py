"""Where the tactile pad meets the world: the object surface in front of the gel, by ray casting.

`GapSensor.gap_mm(data, origin, rotation)` returns, for a grid over the pad's sensing area, the
distance along the pad's +z axis from the undeformed gel surface to the first surface in front of it
(mm; negative = the object has passed the gel plane; +inf = nothing within range). The GelSight
simulation (sim_rig.tactile) turns that map into an image.

Rays start from one point far behind the pad (`mj_multiRay` casts from a single point), which makes
them parallel to within ~1°; the lateral error at the few-mm gaps that matter is well under a pixel.

Before casting, one test per geom asks whether anything the pad can touch comes within reach of the ray
bundle at all (bounding boxes, planes by their side). In free air the map is all +inf without a ray:
0.05–0.12 ms instead of 1.2 for the GelSight's 60×80 ray grid; near an object the test adds ~45 µs to a
~5 ms cast.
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
        # the bundle lies in a capsule around its axis: from the virtual origin to RANGE_M past the gel,
        # as wide as the sensing area's corner rays are there
        self._reach_m = float((BEHIND_M + RANGE_M) / self._cos.min())
        self._radius_m = float(np.hypot(*area_mm) / 2000 * (BEHIND_M + RANGE_M) / BEHIND_M)
        touchable = model.geom_group == OBJECT_GROUP
        if exclude_body >= 0:
            touchable &= model.geom_bodyid != exclude_body
        is_plane = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
        self._boxed = np.nonzero(touchable & ~is_plane)[0]  # geoms with a finite box in their own frame
        self._planes = np.nonzero(touchable & is_plane)[0]
        self._box_centre = model.geom_aabb[self._boxed, :3]
        self._box_half = model.geom_aabb[self._boxed, 3:]

    def gap_mm(self, data: mujoco.MjData, origin: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """`origin`: gel-surface centre in the world (m); `rotation`: 3×3 pad frame, +z = press direction."""
        start = origin - rotation[:, 2] * BEHIND_M
        if not self.in_reach(data, start, rotation[:, 2]):
            self._geomid.fill(-1)
            return np.full(self.shape, np.inf)
        vec = (self._local_dirs @ rotation.T).ravel()
        mujoco.mj_multiRay(self.model, data, start, vec, self._geomgroup, True, self.exclude_body,
                           self._geomid, self._dist, None, len(self._dist), BEHIND_M + RANGE_M)
        along_axis = self._dist * self._cos - BEHIND_M  # distance past the gel plane along +z
        # cutoff culls by bounding volume only (planes always pass): drop far hits here
        hit = (self._geomid >= 0) & (self._dist <= BEHIND_M + RANGE_M)
        self._geomid[~hit] = -1  # touched_geoms and geom_at_min count what is in range only
        gap = np.where(hit, along_axis, np.inf)
        return (gap * 1000.0).reshape(self.shape)

    def in_reach(self, data: mujoco.MjData, start: np.ndarray, axis: np.ndarray) -> bool:
        """Whether a touchable geom may meet the bundle cast from `start` along `axis`. Conservative: the
        bundle's capsule, boxed in each geom's frame, overlaps the geom's bounding box, or comes within
        its radius of a plane's front side."""
        end = start + axis * self._reach_m
        if len(self._planes):
            normals = data.geom_xmat[self._planes].reshape(-1, 3, 3)[:, :, 2]
            points = data.geom_xpos[self._planes]
            nearest = np.minimum(((start - points) * normals).sum(1), ((end - points) * normals).sum(1))
            if (nearest <= self._radius_m).any():
                return True
        if len(self._boxed):
            frames = data.geom_xmat[self._boxed].reshape(-1, 3, 3)  # geom → world
            positions = data.geom_xpos[self._boxed]
            a = np.einsum("nji,nj->ni", frames, start - positions) - self._box_centre  # ends in each box's frame
            b = np.einsum("nji,nj->ni", frames, end - positions) - self._box_centre
            gap = np.maximum(np.minimum(a, b) - self._box_half, -np.maximum(a, b) - self._box_half)
            if (gap <= self._radius_m).all(axis=1).any():  # the segment's box, widened, overlaps on every axis
                return True
        return False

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
