"""Inverse kinematics of the board on the uFactory 850, for choosing reachable poses and joint targets.

The Cartesian controller's IK is local (it follows straight lines from where the arm is), and a board
facing the camera needs the wrist turned over from the tool-down home; so poses are solved here from
several seeds with bounded least squares, and the arm is driven there in joint space.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from services.calibration.geometry import make, rotation_angle_deg
from sim_rig.robots import kinematic_model, robot

ROBOT = "ufactory_850"
BOARD_SITE = "charuco_board"
TCP_SITE = "tcp"
ROTATION_WEIGHT_M = 0.2  # metres of residual per radian: both parts matter at the millimetre/degree scale
POSITION_TOL_M = 5e-4
ANGLE_TOL_DEG = 0.2


class BoardIK:
    """Joint configurations that put the board frame at a base-frame pose."""

    def __init__(self, robot_name: str = ROBOT) -> None:
        self.info = robot(robot_name)
        self.model = kinematic_model(robot_name, "charuco")
        self.data = mujoco.MjData(self.model)
        self.site = self.model.site(BOARD_SITE).id
        self.lo, self.hi = self.model.jnt_range.T.copy()
        self.home = np.array(self.info.home)
        rng = np.random.default_rng(1)
        # A fixed spread of seeds: the board's wrist-over poses lie far from home in joint space.
        self.seeds = [self.home, *(rng.uniform(self.lo, self.hi) for _ in range(6))]

    def board_pose(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        return make(self.data.site_xmat[self.site].reshape(3, 3), self.data.site_xpos[self.site])

    def occluded(self, q: np.ndarray, eye: np.ndarray, points: np.ndarray) -> bool:
        """Whether the arm (visual geoms) hides any of `points` on the board from `eye` at joints `q`."""
        self.board_pose(q)
        board_body = self.model.site_bodyid[self.site]
        groups = np.array([0, 0, 1, 0, 0, 0], dtype=np.uint8)  # group 2: what a camera sees
        hit = np.array([-1], dtype=np.int32)
        for point in points:
            ray = point - eye
            length = float(np.linalg.norm(ray))
            distance = mujoco.mj_ray(self.model, self.data, eye, ray / length, groups, 1, -1, hit)
            if hit[0] >= 0 and distance < length - 2e-3 and self.model.geom_bodyid[hit[0]] != board_body:
                return True
        return False

    def tcp_T_board(self) -> np.ndarray:
        """The board frame in the board tool's TCP frame (fixed by the mount)."""
        mujoco.mj_kinematics(self.model, self.data)
        tcp = self.data.site(TCP_SITE)
        base_T_tcp = make(tcp.xmat.reshape(3, 3), tcp.xpos)
        return np.linalg.inv(base_T_tcp) @ make(self.data.site_xmat[self.site].reshape(3, 3),
                                                self.data.site_xpos[self.site])

    def solve(self, base_T_board: np.ndarray, near: np.ndarray | None = None) -> np.ndarray | None:
        """A joint configuration reaching the pose (closest to `near` first), or None if none is found."""
        target_r = base_T_board[:3, :3]
        jac_p, jac_r = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))

        def residual(q: np.ndarray) -> np.ndarray:
            pose = self.board_pose(q)
            rot = Rotation.from_matrix(target_r.T @ pose[:3, :3]).as_rotvec()
            return np.r_[pose[:3, 3] - base_T_board[:3, 3], ROTATION_WEIGHT_M * rot]

        def jacobian(q: np.ndarray) -> np.ndarray:
            self.board_pose(q)
            mujoco.mj_comPos(self.model, self.data)  # the Jacobian reads cdof, which kinematics alone leaves unset
            mujoco.mj_jacSite(self.model, self.data, jac_p, jac_r, self.site)
            return np.vstack([jac_p, ROTATION_WEIGHT_M * target_r.T @ jac_r])  # small-error approximation

        seeds = ([] if near is None else [np.clip(near, self.lo, self.hi)]) + self.seeds
        for seed in seeds:
            q = least_squares(residual, seed, jac=jacobian, bounds=(self.lo, self.hi), xtol=1e-10,
                              ftol=1e-12, max_nfev=60).x
            pose = self.board_pose(q)
            if (np.linalg.norm(pose[:3, 3] - base_T_board[:3, 3]) < POSITION_TOL_M
                    and rotation_angle_deg(pose, base_T_board) < ANGLE_TOL_DEG):
                return self._unwrap(q, near)
        return None

    def _unwrap(self, q: np.ndarray, near: np.ndarray | None) -> np.ndarray:
        """Joints with ±360° range: take the turn nearest the present configuration (shorter moves)."""
        if near is None:
            return q
        out = q.copy()
        for i in range(len(q)):
            for turn in (-2 * math.pi, 2 * math.pi):
                alt = out[i] + turn
                if self.lo[i] <= alt <= self.hi[i] and abs(alt - near[i]) < abs(out[i] - near[i]):
                    out[i] = alt
        return out
