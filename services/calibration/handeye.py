"""The eye-to-hand solve and its residuals.

For a camera fixed beside the arm, `cv2.calibrateHandEye` is given the *inverted* gripper poses
(gripper_T_base in place of base_T_gripper) and the board poses in the camera (camera_T_board); what
it then returns as "camera to gripper" is camera to base, i.e. base_T_camera (OpenCV's documented
eye-to-hand use).

The pinned OpenCV (5.0.0 wheels) ships the method constants but not `calibrateHandEye` itself in its
Python bindings, so `handeye_numpy.py` carries the same two methods (Tsai–Lenz, Park–Martin) on the
same inputs; OpenCV's is used wherever it exists.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass

import cv2
import numpy as np

from services.calibration import handeye_numpy
from services.calibration.geometry import invert, make, mean_transform, rotation_angle_deg, translation_mm

METHODS = {"tsai": cv2.CALIB_HAND_EYE_TSAI, "park": cv2.CALIB_HAND_EYE_PARK}


@dataclass(frozen=True)
class Residuals:
    """Per-pose disagreement between the board pose the solve predicts in the camera and the observed one."""

    rotation_deg: list[float]
    translation_mm: list[float]

    @property
    def median_rotation_deg(self) -> float:
        return statistics.median(self.rotation_deg)

    @property
    def median_translation_mm(self) -> float:
        return statistics.median(self.translation_mm)


@dataclass(frozen=True)
class HandEyeResult:
    base_T_camera: np.ndarray
    gripper_T_board: np.ndarray  # the board's mount on the flange, estimated with it
    method: str
    residuals: Residuals
    candidates: dict[str, Residuals]  # every method tried, for the report


def residuals(base_T_camera: np.ndarray, base_T_gripper: list[np.ndarray],
              camera_T_board: list[np.ndarray]) -> tuple[np.ndarray, Residuals]:
    """Estimate the fixed gripper_T_board from all poses, then compare prediction and observation per pose."""
    mounts = [invert(g) @ base_T_camera @ c for g, c in zip(base_T_gripper, camera_T_board, strict=True)]
    gripper_T_board = mean_transform(mounts)
    camera_T_base = invert(base_T_camera)
    rot, trans = [], []
    for g, observed in zip(base_T_gripper, camera_T_board, strict=True):
        predicted = camera_T_base @ g @ gripper_T_board
        rot.append(rotation_angle_deg(predicted, observed))
        trans.append(translation_mm(predicted, observed))
    return gripper_T_board, Residuals(rot, trans)


def solve_eye_to_hand(base_T_gripper: list[np.ndarray], camera_T_board: list[np.ndarray],
                      methods: tuple[str, ...] = ("tsai", "park")) -> HandEyeResult:
    """base_T_camera from ≥ 3 pose pairs; of the methods tried, the one with the lower median residual."""
    if len(base_T_gripper) < 3 or len(base_T_gripper) != len(camera_T_board):
        raise ValueError(f"hand-eye needs ≥ 3 matching pose pairs, got {len(base_T_gripper)} and "
                         f"{len(camera_T_board)}")
    gripper_T_base = [invert(g) for g in base_T_gripper]
    r_g = [t[:3, :3] for t in gripper_T_base]
    t_g = [t[:3, 3].reshape(3, 1) for t in gripper_T_base]
    r_c = [t[:3, :3] for t in camera_T_board]
    t_c = [t[:3, 3].reshape(3, 1) for t in camera_T_board]
    best: HandEyeResult | None = None
    tried: dict[str, Residuals] = {}
    for name in methods:
        if hasattr(cv2, "calibrateHandEye"):
            rotation, translation = cv2.calibrateHandEye(r_g, t_g, r_c, t_c, method=METHODS[name])
        else:
            rotation, translation = handeye_numpy.calibrate_hand_eye(r_g, t_g, r_c, t_c, name)
        base_T_camera = make(rotation, translation)
        mount, res = residuals(base_T_camera, base_T_gripper, camera_T_board)
        tried[name] = res
        # Translation decides (the acceptance is in mm); rotation residuals move with it.
        if best is None or (res.median_translation_mm, res.median_rotation_deg) < (
                best.residuals.median_translation_mm, best.residuals.median_rotation_deg):
            best = HandEyeResult(base_T_camera, mount, name, res, tried)
    assert best is not None
    return best
