"""`BusDriver` end to end over real Zenoh: rig (fast mode, board on the arm) → arm and sensors services
→ calibration → SET_EXTRINSICS, checked against the rig's camera truth."""

from __future__ import annotations

from pathlib import Path

import pytest

from services.calibration import BusDriver, CalibrationRun, ViewBox, load_transform, sample_board_poses
from services.calibration.geometry import rotation_angle_deg, translation_mm
from services.calibration.storage import matrix
from services.core import Node
from sim_rig.scene import Scene
from sim_rig.world import World
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow
SCENE = "name: calibration\nseed: 0\ncamera: {resolution: 1280x720}\narm_tool: charuco\nobjects: []\n"
POSES = 6


async def test_bus_calibration_moves_the_arm_sees_the_board_and_stores_extrinsics(bus: Bus, node: Node,
                                                                                  tmp_path: Path) -> None:
    scene_file = tmp_path / "calibration.yaml"
    scene_file.write_text(SCENE)
    none = {f"TACTEX_SENSORS_{k}_BACKEND": "none" for k in ("TACTILE", "AUDIO", "SCALE", "WRENCH")}
    bus.spawn("-m", "sim_rig", env={"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_SCENE": str(scene_file),
                                    "TACTEX_RIG_CAMERA_HZ": "10"})
    await wait_alive(node, "rig", timeout=30)
    bus.spawn("-m", "services.sensors", env={**none, "TACTEX_SENSORS_CALIBRATION_DIR": str(tmp_path / "store")})
    bus.spawn("-m", "services.arm")
    await wait_alive(node, "sensors", timeout=30)
    await wait_alive(node, "arm", timeout=30)

    scene = Scene.load(scene_file)
    driver = BusDriver(node, arm="main", camera="table", speed_mps=0.5, frame_timeout_s=15.0)
    poses = sample_board_poses(ViewBox.from_camera_spec(scene.camera), POSES, seed=4, ik=driver.ik)
    try:
        report = await CalibrationRun(driver).run(poses)
    finally:
        await driver.close()
    truth = World(scene).camera_truth()  # the same scene built here: the camera is fixed by the scene file
    rot = rotation_angle_deg(report.result.base_T_camera, truth)
    trans = translation_mm(report.result.base_T_camera, truth)
    print(f"bus calibration: {report.used} of {POSES} poses used, error {rot:.4f} deg, {trans:.3f} mm")
    assert report.used >= POSES - 1 and rot < 1.0 and trans < 4.0
    assert report.published == report.transform  # the sensors service stored and echoed it
    stored = sorted((tmp_path / "store").glob("*.json"))
    assert stored and matrix(load_transform(stored[0])) == pytest.approx(report.result.base_T_camera, abs=1e-9)
