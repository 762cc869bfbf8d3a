"""Typed refusals of the arm controllers, so a driver can answer with a typed reply (DESIGN §3)."""

from __future__ import annotations

import numpy as np

from sim_rig.robots import Workspace


class MotionError(Exception):
    """A motion the controller refuses or gives up on. The arm holds its last commanded pose."""


class WorkspaceError(MotionError, ValueError):
    """The target lies outside the robot's workspace. Raised by `move_to`, before anything moves."""

    def __init__(self, robot: str, position: np.ndarray, workspace: Workspace) -> None:
        self.robot = robot
        self.position = np.asarray(position, dtype=float).copy()
        self.workspace = workspace
        w, p = workspace, np.round(self.position, 4).tolist()
        super().__init__(f"{robot}: target {p} m (base frame) is outside the workspace box {w.lo}..{w.hi} m "
                         f"at {w.min_radius}..{w.max_radius} m from the base axis")

    def __reduce__(self) -> tuple:  # the arguments, not the message: it crosses worker processes
        return type(self), (self.robot, self.position, self.workspace)


class UnreachableError(MotionError):
    """Inverse kinematics cannot bring the tool site within tolerance of the target."""

    def __init__(self, robot: str, reason: str, position_error_m: float, orientation_error_rad: float) -> None:
        self.robot = robot
        self.position_error_m = float(position_error_m)
        self.orientation_error_rad = float(orientation_error_rad)
        left = ""
        if np.isfinite(self.position_error_m):
            left = (f" (left {self.position_error_m * 1e3:.2f} mm, "
                    f"{np.degrees(self.orientation_error_rad):.2f} deg off)")
        self.reason = reason
        super().__init__(f"{robot}: {reason}{left}")

    def __reduce__(self) -> tuple:
        return type(self), (self.robot, self.reason, self.position_error_m, self.orientation_error_rad)
