"""One calibration run: visit the poses, detect the board in each view, solve, report."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from schemas.base import Transform
from services.calibration.board import MIN_CORNERS, detect_board
from services.calibration.drivers import Driver
from services.calibration.handeye import HandEyeResult, solve_eye_to_hand
from services.calibration.sampling import SampledPose
from services.calibration.storage import to_transform


@dataclass
class PoseRecord:
    index: int
    status: str  # "ok", "not detected", "unreachable"
    corners: int = 0
    reprojection_px: float | None = None
    base_T_gripper: np.ndarray | None = None
    camera_T_board: np.ndarray | None = None

    def line(self) -> str:
        if self.status == "ok":
            return f"pose {self.index:2d}: {self.corners:2d} corners, reprojection {self.reprojection_px:.3f} px"
        return f"pose {self.index:2d}: skipped ({self.status})"


@dataclass
class CalibrationReport:
    poses: list[PoseRecord] = field(default_factory=list)
    result: HandEyeResult | None = None
    transform: Transform | None = None
    published: Transform | None = None

    @property
    def used(self) -> int:
        return sum(p.status == "ok" for p in self.poses)

    @property
    def skipped(self) -> int:
        return len(self.poses) - self.used


class CalibrationRun:
    def __init__(self, driver: Driver, camera: str = "table", min_corners: int = MIN_CORNERS,
                 on_pose: Callable[[PoseRecord], None] | None = None) -> None:
        self.driver, self.camera, self.min_corners = driver, camera, min_corners
        self.on_pose = on_pose

    async def run(self, poses: list[SampledPose], publish: bool = True) -> CalibrationReport:
        """Visit every pose; poses the arm cannot reach or where the board is not found are counted as
        skipped. Raises ValueError when fewer than 3 views remain to solve with."""
        report = CalibrationReport()
        for i, pose in enumerate(poses):
            record = await self._visit(i, pose)
            report.poses.append(record)
            if self.on_pose is not None:
                self.on_pose(record)
        good = [p for p in report.poses if p.status == "ok"]
        report.result = solve_eye_to_hand([p.base_T_gripper for p in good], [p.camera_T_board for p in good])
        report.transform = to_transform(report.result, self.camera)
        if publish:
            report.published = await self.driver.publish(report.transform)
        return report

    async def _visit(self, index: int, pose: SampledPose) -> PoseRecord:
        gripper = await self.driver.move_board(pose)
        if gripper is None:
            return PoseRecord(index, "unreachable")
        frame = await self.driver.capture()
        detection = detect_board(frame.rgb, frame.camera, frame.distortion, self.min_corners)
        if detection is None:
            return PoseRecord(index, "not detected")
        return PoseRecord(index, "ok", detection.corners, detection.reprojection_px, gripper,
                          detection.camera_T_board)
