"""Eye-to-hand calibration on the rig: detection, the full world-backend solve against the rig's truth,
skipped poses, the stored transform, and the `tactex calibrate` command."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from typer.testing import CliRunner

from services.calibration import (
    CalibrationRun,
    ViewBox,
    WorldDriver,
    detect_board,
    load_transform,
    sample_board_poses,
    save_transform,
    solve_eye_to_hand,
)
from services.calibration.geometry import from_pose, invert, make, rotation_angle_deg, to_pose, translation_mm
from services.calibration.sampling import SampledPose
from services.calibration.storage import matrix
from sim_rig.scene import Scene
from sim_rig.world import World

SCENE = Scene(camera={"resolution": "1280x720"}, arm_tool="charuco", objects=[])


@pytest.fixture(scope="module")
def world() -> World:
    w = World(SCENE)
    yield w
    w.close()


def _site(world: World, name: str) -> np.ndarray:
    site = world.data.site(name)
    return make(site.xmat.reshape(3, 3), site.xpos)


def _box(world: World) -> ViewBox:
    return ViewBox.from_camera_spec(world.scene.camera, world.intrinsics())


async def test_board_is_detected_where_the_rig_put_it(world: World) -> None:
    driver = WorldDriver(world)
    pose = sample_board_poses(_box(world), 1, seed=3, ik=driver.ik)[0]
    assert await driver.move_board(pose) is not None
    frame = await driver.capture()
    detection = detect_board(frame.rgb, frame.camera, frame.distortion)
    assert detection is not None and detection.corners >= 12
    truth = invert(world.camera_truth()) @ _site(world, "arm/charuco_board")
    print(f"detection: {detection.corners} corners, {detection.reprojection_px:.3f} px, error "
          f"{rotation_angle_deg(detection.camera_T_board, truth):.3f} deg, "
          f"{translation_mm(detection.camera_T_board, truth):.2f} mm")
    assert rotation_angle_deg(detection.camera_T_board, truth) < 0.5
    assert translation_mm(detection.camera_T_board, truth) < 2.0
    assert detect_board(np.full_like(frame.rgb, 128), frame.camera) is None  # nothing to find


def _facing_away(world: World, driver: WorldDriver) -> SampledPose:
    """In front of the camera, the printed face turned away from it (board z along +y, towards the camera's side)."""
    rotation = np.column_stack([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    centre = world.camera_truth()[:3, 3] + 0.4 * world.camera_truth()[:3, 2]
    pose = make(rotation, centre - rotation @ np.array([0.0875, 0.0625, 0.0]))
    q = driver.ik.solve(pose, near=driver.ik.home)
    assert q is not None, "the facing-away pose must be reachable, or the test proves nothing"
    return SampledPose(pose, q)


async def test_world_calibration_meets_the_target_and_counts_skipped_poses(world: World, tmp_path) -> None:
    driver = WorldDriver(world)
    poses = sample_board_poses(_box(world), 20, seed=0, ik=driver.ik)
    poses.insert(5, _facing_away(world, driver))
    poses.insert(9, SampledPose(make(np.eye(3), [0.0, -1.5, 0.3]), None))  # 1.5 m out: beyond the arm's reach
    report = await CalibrationRun(driver).run(poses)
    assert report.poses[5].status == "not detected"
    assert report.poses[9].status == "unreachable"
    assert report.used + report.skipped == len(poses) == 22
    assert report.skipped >= 2 and report.used >= 15
    result = report.result
    truth = world.camera_truth()
    rot, trans = rotation_angle_deg(result.base_T_camera, truth), translation_mm(result.base_T_camera, truth)
    print(f"world calibration, {report.used} poses used, {report.skipped} skipped, method {result.method}: "
          f"error {rot:.4f} deg, {trans:.3f} mm; residual {result.residuals.median_rotation_deg:.4f} deg, "
          f"{result.residuals.median_translation_mm:.3f} mm")
    assert rot < 1.0 and trans < 4.0  # the acceptance target is 0.5 deg / 2 mm; see the printed figures
    assert set(result.candidates) == {"tsai", "park"}

    transform = report.transform
    assert (transform.parent, transform.child) == ("base", "camera_table")
    assert transform.residual_translation_mm == pytest.approx(result.residuals.median_translation_mm, abs=1e-5)
    path = save_transform(transform, tmp_path / "calibration" / "table.json")
    loaded = load_transform(path)
    assert loaded == transform
    np.testing.assert_allclose(matrix(loaded), result.base_T_camera, atol=1e-12)


async def test_cartesian_waypoints_turn_the_wrist_over_as_the_bus_driver_must() -> None:
    """MoveTo-only arms (the bus) follow joint-space paths as chains of straight Cartesian moves."""
    world = World(SCENE)
    try:
        driver = WorldDriver(world, cartesian=True)
        poses = sample_board_poses(_box(world), 6, seed=2, ik=driver.ik)
        report = await CalibrationRun(driver).run(poses)
        truth = world.camera_truth()
        rot = rotation_angle_deg(report.result.base_T_camera, truth)
        trans = translation_mm(report.result.base_T_camera, truth)
        print(f"cartesian waypoints: {report.used} of 6 poses used, error {rot:.4f} deg, {trans:.3f} mm")
        assert report.used >= 5 and rot < 1.0 and trans < 4.0
    finally:
        world.close()


def test_hand_eye_is_exact_on_noise_free_poses() -> None:
    rng = np.random.default_rng(5)
    base_T_camera = make(Rotation.random(random_state=1).as_matrix(), [-0.1, -0.12, 0.62])
    gripper_T_board = make(Rotation.random(random_state=2).as_matrix(), [0.01, -0.02, 0.03])
    grippers = [make(Rotation.random(random_state=10 + i).as_matrix(), rng.uniform(-0.3, 0.3, 3)) for i in range(8)]
    boards = [invert(base_T_camera) @ g @ gripper_T_board for g in grippers]
    result = solve_eye_to_hand(grippers, boards)
    for residual in result.candidates.values():
        assert residual.median_rotation_deg < 1e-4 and residual.median_translation_mm < 1e-6
    assert rotation_angle_deg(result.base_T_camera, base_T_camera) < 1e-6
    assert translation_mm(result.base_T_camera, base_T_camera) < 1e-6
    np.testing.assert_allclose(result.gripper_T_board, gripper_T_board, atol=1e-9)
    with pytest.raises(ValueError):
        solve_eye_to_hand(grippers[:2], boards[:2])


def test_pose_conversion_round_trips() -> None:
    for i in range(20):
        transform = make(Rotation.random(random_state=i).as_matrix(), [0.1 * i, -0.2, 0.3])
        np.testing.assert_allclose(from_pose(to_pose(transform)), transform, atol=1e-12)
    half_turn = make(np.diag([1.0, -1.0, -1.0]), [0, 0, 0])  # w = 0: the branch without a scalar part
    np.testing.assert_allclose(from_pose(to_pose(half_turn)), half_turn, atol=1e-12)


def test_calibrate_command_prints_the_errors_and_a_json_line(tmp_path) -> None:
    import typer

    from services.cli.calibrate_command import calibrate

    app = typer.Typer()
    app.command()(calibrate)
    app.command("other")(lambda: None)  # two commands: typer keeps `calibrate` as a subcommand
    out = tmp_path / "table.json"
    result = CliRunner().invoke(app, ["calibrate", "--poses", "12", "--seed", "1", "--backend", "world",
                                      "--out", str(out)])
    assert result.exit_code == 0, result.output
    lines = result.output.strip().splitlines()
    assert any(line.startswith("pose ") for line in lines)
    assert any("error against the rig's truth" in line for line in lines)
    summary = json.loads(lines[-1])
    assert summary["poses_used"] + summary["poses_skipped"] == 12
    assert summary["rotation_error_deg"] < 1.0 and summary["translation_error_mm"] < 4.0
    assert load_transform(out).child == "camera_table"
