"""Eye-to-hand calibration of the table camera: the arm carries a ChArUco board through random poses,
each view gives camera_T_board by solvePnP, and `cv2.calibrateHandEye` on the inverted gripper poses
gives base_T_camera, stored as a `schemas.base.Transform` with its residuals.

    driver = WorldDriver(world)                      # or BusDriver(node) over Zenoh
    poses = sample_board_poses(ViewBox.from_camera_spec(world.scene.camera), 40, seed=0, ik=driver.ik)
    report = await CalibrationRun(driver).run(poses)
    save_transform(report.transform, "var/calibration/table.json")
"""

from services.calibration.board import Detection, detect_board
from services.calibration.drivers import BusDriver, Driver, Frame, WorldDriver
from services.calibration.handeye import HandEyeResult, Residuals, solve_eye_to_hand
from services.calibration.ik import BoardIK
from services.calibration.run import CalibrationReport, CalibrationRun, PoseRecord
from services.calibration.sampling import ViewBox, sample_board_poses
from services.calibration.storage import load_transform, save_transform, to_transform

__all__ = [
    "BoardIK",
    "BusDriver",
    "CalibrationReport",
    "CalibrationRun",
    "Detection",
    "Driver",
    "Frame",
    "HandEyeResult",
    "PoseRecord",
    "Residuals",
    "ViewBox",
    "WorldDriver",
    "detect_board",
    "load_transform",
    "sample_board_poses",
    "save_transform",
    "solve_eye_to_hand",
    "to_transform",
]
