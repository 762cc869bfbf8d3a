"""Random board poses in front of the camera, from the camera's nominal mounting (not its calibration).

Positions lie in a frustum slice the camera sees; the printed face turns towards the camera, leaned
towards the horizontal by `lean_deg` (the uFactory's wrist, J5 ≤ 124°, cannot turn the board square
to a camera looking 60° down from above its base), then tilted at random by up to `tilt_deg` about
two axes in the board plane and turned about its normal: the rotation spread hand-eye needs.
A pose is kept only if the whole board lies inside the nominal field of view and, with an IK, if the
arm reaches it and no link stands between the camera and the board (the forearm often passes under this
camera); views that still fail at run time are skipped and counted there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from services.calibration.geometry import make
from services.calibration.ik import BoardIK
from sim_rig.robots import charuco


@dataclass(frozen=True)
class ViewBox:
    """Where boards may go: depths along the nominal optical axis and a fraction of the field of view."""

    camera_position: tuple[float, float, float]
    camera_target: tuple[float, float, float]
    half_fov_deg: tuple[float, float] = (34.0, 21.0)  # D435 colour: ~69° × 42°
    depth_m: tuple[float, float] = (0.32, 0.50)
    fov_fraction: float = 0.45  # of the half field of view, so the 175 mm board stays in the image

    @classmethod
    def from_camera_spec(cls, spec: object, intrinsics: tuple[float, float, float, float] | None = None) -> ViewBox:
        """From `sim_rig.scene.CameraSpec` (or anything with `position` and `target`)."""
        fov = (34.0, 21.0)
        if intrinsics is not None:
            fx, fy, cx, cy = intrinsics
            fov = (math.degrees(math.atan(cx / fx)), math.degrees(math.atan(cy / fy)))
        return cls(tuple(spec.position), tuple(spec.target), fov)  # type: ignore[attr-defined]

    def axes(self) -> np.ndarray:
        """Nominal camera axes as columns, OpenCV convention (x right, y down, z forward)."""
        position, target = np.array(self.camera_position), np.array(self.camera_target)
        forward = (target - position) / np.linalg.norm(target - position)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        return np.column_stack([right, down, forward])


    def sees(self, points: np.ndarray, margin: float = 0.92) -> bool:
        """All points in front of the nominal camera, within `margin` of its half field of view."""
        local = (points - np.array(self.camera_position)) @ self.axes()
        if np.any(local[:, 2] <= 0.05):
            return False
        limits = np.tan(np.radians(self.half_fov_deg)) * margin
        return bool(np.all(np.abs(local[:, :2] / local[:, 2:3]) <= limits))


# Board outline and centre in the board frame: what must be seen for most corners to be found.
_W, _H = charuco.board_size_m()
_OUTLINE = np.array([[0, 0, 0], [_W, 0, 0], [_W, _H, 0], [0, _H, 0], [_W / 2, _H / 2, 0]])


@dataclass(frozen=True)
class SampledPose:
    base_T_board: np.ndarray
    q: np.ndarray | None  # a joint solution, when an IK was given


def _facing(axes: np.ndarray, lean_deg: float) -> np.ndarray:
    """Unit normal out of the printed face: towards the camera, leaned towards the horizontal."""
    toward = -axes[:, 2]
    horizontal = np.array([toward[0], toward[1], 0.0])
    if np.linalg.norm(horizontal) < 1e-6:
        return toward
    horizontal /= np.linalg.norm(horizontal)
    elevation = math.asin(float(np.clip(toward[2], -1, 1)))
    lean = min(math.radians(lean_deg), elevation)
    axis = np.cross(toward, [0.0, 0.0, 1.0])
    axis /= np.linalg.norm(axis)
    return Rotation.from_rotvec(-axis * lean).apply(toward)


def sample_board_poses(box: ViewBox, n: int, seed: int = 0, ik: BoardIK | None = None, *, tilt_deg: float = 25.0,
                       yaw_deg: float = 45.0, lean_deg: float = 30.0, max_tries: int = 30) -> list[SampledPose]:
    """`n` seeded board poses (base_T_board); with `ik`, only reachable ones, each with its joints."""
    rng = np.random.default_rng(seed)
    axes = box.axes()
    normal = _facing(axes, lean_deg)
    # Base orientation: board z into the board (away from the camera), board x along the image's x.
    z = -normal
    x = axes[:, 0] - (axes[:, 0] @ z) * z
    x /= np.linalg.norm(x)
    nominal = np.column_stack([x, np.cross(z, x), z])
    half = np.array(charuco.board_size_m() + (0.0,)) / 2
    poses: list[SampledPose] = []
    near = None if ik is None else ik.home
    for _ in range(n * max_tries):
        if len(poses) == n:
            break
        depth = rng.uniform(*box.depth_m)
        u, v = (np.tan(np.radians(box.half_fov_deg)) * box.fov_fraction * rng.uniform(-1, 1, 2)) * depth
        centre = np.array(box.camera_position) + axes @ np.array([u, v, depth])
        tilt = rng.uniform(-1, 1, 2) * math.radians(tilt_deg)
        tilt *= min(1.0, math.radians(tilt_deg) / max(np.linalg.norm(tilt), 1e-12))  # within a cone
        yaw = math.radians(rng.uniform(-yaw_deg, yaw_deg))
        rotation = nominal @ Rotation.from_rotvec([tilt[0], tilt[1], 0.0]).as_matrix() \
            @ Rotation.from_rotvec([0.0, 0.0, yaw]).as_matrix()
        pose = make(rotation, centre - rotation @ half)
        corners = (pose @ np.c_[_OUTLINE, np.ones(len(_OUTLINE))].T).T[:, :3]
        if not box.sees(corners):
            continue
        q = None
        if ik is not None:
            q = ik.solve(pose, near=near)
            if q is None or ik.occluded(q, np.array(box.camera_position), corners):
                continue
            near = q
        poses.append(SampledPose(pose, q))
    return poses
