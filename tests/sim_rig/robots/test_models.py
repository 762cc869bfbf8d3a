"""Every arm model compiles, holds still at home, has limited joints; kinematics match the published tables."""

from __future__ import annotations

import math

import cv2
import mujoco
import numpy as np
import pytest

from sim_rig.robots import ROBOTS, charuco, kinematic_model, load_spec

# (lower, upper) in rad: uFactory 850 spec / xarm_ros URDF, Franka Panda datasheet.
JOINT_LIMITS = {
    "ufactory_850": [(-6.2832, 6.2832), (-2.3038, 2.3038), (-4.2237, 0.0611), (-6.2832, 6.2832),
                     (-2.1642, 2.1642), (-6.2832, 6.2832)],
    "franka_panda": [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                     (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)],
}


def _mdh(rows: list[tuple[float, float, float, float]], q: np.ndarray) -> np.ndarray:
    """Craig's modified DH: T = RotX(alpha) TransX(a) RotZ(theta + offset) TransZ(d), row by row."""
    transform = np.eye(4)
    for (a, alpha, d, offset), theta in zip(rows, q, strict=True):
        ca, sa = math.cos(alpha), math.sin(alpha)
        ct, st = math.cos(theta + offset), math.sin(theta + offset)
        step = np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                         [0, 0, 0, 1]])
        transform = transform @ step
    return transform


def _site_transform(model: mujoco.MjModel, data: mujoco.MjData, site: str) -> np.ndarray:
    transform = np.eye(4)
    transform[:3, :3] = data.site(site).xmat.reshape(3, 3)
    transform[:3, 3] = data.site(site).xpos
    return transform


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_model_and_scene_compile_and_hold_home_for_two_seconds(name: str) -> None:
    info = ROBOTS[name]
    scene = mujoco.MjModel.from_xml_path(str(info.xml.parent / "scene.xml"))
    assert scene.opt.timestep == 0.001 and scene.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    model = load_spec(name).compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    home = data.qpos.copy()
    np.testing.assert_allclose(home[: info.dof], info.home, atol=1e-6)
    for _ in range(2000):
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert not any(w.number for w in data.warning), "MuJoCo warned during the run"
    assert np.abs(data.qpos - home).max() < 1e-4, "drifted away from home under gravity"
    assert data.ncon == 0, "self-contact at home"


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_joints_are_limited_and_driven_by_position_servos(name: str) -> None:
    info = ROBOTS[name]
    model = load_spec(name).compile()
    for joint, actuator, (lo, hi) in zip(info.joints, info.actuators, JOINT_LIMITS[name], strict=True):
        j, a = model.joint(joint), model.actuator(actuator)
        assert j.limited[0] and j.range[0] == pytest.approx(lo) and j.range[1] == pytest.approx(hi)
        assert model.actuator_trnid[a.id, 0] == j.id
        kp = a.gainprm[0]
        assert kp > 0 and a.biasprm[1] == -kp and a.biasprm[2] < 0, "not a damped position servo"
        np.testing.assert_allclose(a.ctrlrange, j.range)
        assert a.forcelimited[0] and a.forcerange[1] > 0
    assert len(info.home) == info.dof and len(info.joint_speed) == info.dof


def test_panda_forward_kinematics_matches_the_published_dh_table() -> None:
    a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088]
    d = [0.333, 0, 0.316, 0, 0.384, 0, 0]
    alpha = [0, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2]
    rows = [(a[i], alpha[i], d[i], 0.0) for i in range(7)] + [(0.0, 0.0, 0.107, 0.0)]  # flange
    model = kinematic_model("franka_panda")
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        expected = _mdh(rows, np.append(q, 0.0))
        actual = _site_transform(model, data, "flange")
        assert np.abs(actual[:3, 3] - expected[:3, 3]).max() <= 1e-6
        assert np.abs(actual[:3, :3] - expected[:3, :3]).max() <= 1e-6


def test_ufactory_forward_kinematics_matches_the_vendor_dh_table() -> None:
    # uFactory's modified DH table for the 850: (a, alpha, d, theta offset), lengths in metres.
    rows = [(0, 0, 0.364, 0), (0, math.pi / 2, 0, math.pi / 2), (0.39, math.pi, 0, math.pi / 2),
            (0.15, -math.pi / 2, 0.426, 0), (0, -math.pi / 2, 0, 0), (0, math.pi / 2, 0.09, 0)]
    model = kinematic_model("ufactory_850")
    data = mujoco.MjData(model)
    rng = np.random.default_rng(8)
    for _ in range(10):
        q = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        expected, actual = _mdh(rows, q), _site_transform(model, data, "flange")
        assert np.abs(actual - expected).max() <= 1e-6
    # Reach: the wrist centre's farthest distance from the shoulder axis is 390 + |(150, 426)| mm.
    assert 0.39 + math.hypot(0.15, 0.426) == pytest.approx(0.8416, abs=1e-4)


def test_gelsight_pad_has_the_mini_sensing_area_and_presses_along_site_z() -> None:
    model = load_spec("ufactory_850").compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    pad = model.geom("gelsight_pad")
    assert 2 * pad.size[0] == pytest.approx(0.0186) and 2 * pad.size[1] == pytest.approx(0.0143)
    site = data.site("gelsight")
    pad_z = data.geom("gelsight_pad").xmat.reshape(3, 3)[:, 2]
    surface = data.geom("gelsight_pad").xpos + pad.size[2] * pad_z
    np.testing.assert_allclose(site.xpos, surface, atol=1e-9)  # at the pad's outer face ...
    np.testing.assert_allclose(site.xmat.reshape(3, 3)[:, 2], pad_z, atol=1e-9)  # ... +z out of it
    np.testing.assert_allclose(site.xmat.reshape(3, 3)[:, 2], [0, 0, -1], atol=1e-6)  # home presses down
    np.testing.assert_allclose(data.site("tcp").xpos, site.xpos, atol=1e-9)


def test_panda_gripper_fingers_move_together_to_the_commanded_width() -> None:
    model = load_spec("franka_panda").compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    data.ctrl[model.actuator("gripper").id] = 0.03
    for _ in range(1500):
        mujoco.mj_step(model, data)
    left, right = data.joint("finger_joint1").qpos[0], data.joint("finger_joint2").qpos[0]
    assert left + right == pytest.approx(0.03, abs=5e-4) and left == pytest.approx(right, abs=5e-4)
    gap = np.linalg.norm(data.site("left_pad").xpos - data.site("right_pad").xpos)
    assert gap == pytest.approx(0.03, abs=5e-4)
    np.testing.assert_allclose(data.site("tcp").xpos, (data.site("left_pad").xpos + data.site("right_pad").xpos) / 2,
                               atol=5e-4)
    # Each pad's +z points at the other pad.
    towards = (data.site("right_pad").xpos - data.site("left_pad").xpos) / gap
    assert data.site("left_pad").xmat.reshape(3, 3)[:, 2] @ towards == pytest.approx(1, abs=1e-3)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_attached_with_a_prefix_every_registered_name_resolves(name: str) -> None:
    info = ROBOTS[name]
    scene = mujoco.MjSpec()
    scene.option.timestep = 0.001
    scene.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    table = scene.worldbody.add_body(name="table", pos=[0.2, -0.1, 0.75])
    frame = table.add_frame(pos=[0.05, 0.0, 0.0], quat=[math.cos(0.3), 0, 0, math.sin(0.3)])
    scene.attach(load_spec(name), prefix="arm0/", frame=frame)
    model = scene.compile()
    for joint in info.joint_names("arm0/"):
        model.joint(joint)
    for actuator in info.actuator_names("arm0/"):
        model.actuator(actuator)
    model.site(info.site_name(prefix="arm0/"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.body("arm0/" + info.base_body).xpos, [0.25, -0.1, 0.75], atol=1e-9)


def test_charuco_tool_matches_opencv_board_and_is_detected_where_the_site_is() -> None:
    texture = cv2.imread(str(charuco.TEXTURE), cv2.IMREAD_GRAYSCALE)
    np.testing.assert_array_equal(texture, charuco.texture_image())  # the committed PNG is OpenCV's board
    board = charuco.board()
    assert board.getChessboardSize() == (7, 5) and board.getSquareLength() == pytest.approx(0.025)
    assert board.getMarkerLength() == pytest.approx(0.018)

    spec = load_spec("ufactory_850", tool="charuco")
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 640, 480
    spec.visual.quality.shadowsize = 0
    spec.worldbody.add_light(pos=[1.5, 0, 0.6], dir=[-1, 0, 0], castshadow=False)
    spec.worldbody.add_camera(name="cam", pos=[0.95, 0.02, 0.42], xyaxes=[0, 1, 0, 0, 0, 1], fovy=45)
    model = spec.compile()
    assert "gelsight" not in {model.body(i).name for i in range(model.nbody)}
    width, height = charuco.board_size_m()
    assert 2 * model.geom_size[model.body("charuco_board").geomadr[0], :2] == pytest.approx([width, height])
    data = mujoco.MjData(model)
    # Board centre at (0.5, 0, 0.4), its face towards the camera in front, turned 0.2 rad about the view axis.
    data.qpos[:] = [0.0, -0.2406, -0.6111, 0.0, 1.2003, -1.3708]
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, 480, 640) as renderer:
        renderer.update_scene(data, "cam")
        gray = cv2.cvtColor(renderer.render(), cv2.COLOR_RGB2GRAY)
    corners, ids, _, _ = cv2.aruco.CharucoDetector(board).detectBoard(gray)
    assert ids is not None and len(ids) >= 20
    f = 240 / math.tan(math.radians(45 / 2))
    camera_matrix = np.array([[f, 0, 320], [0, f, 240], [0, 0, 1.0]])
    ok, rvec, tvec = cv2.solvePnP(board.getChessboardCorners()[ids.ravel()], corners, camera_matrix, None)
    assert ok
    cam = data.camera("cam")
    world_from_cv = cam.xmat.reshape(3, 3) @ np.diag([1, -1, -1])  # OpenCV camera: y down, z forward
    position = cam.xpos + world_from_cv @ tvec.ravel()
    rotation = world_from_cv @ cv2.Rodrigues(rvec)[0]
    site = data.site("charuco_board")
    assert np.linalg.norm(position - site.xpos) < 2e-3
    angle = math.acos(np.clip((np.trace(rotation.T @ site.xmat.reshape(3, 3)) - 1) / 2, -1, 1))
    assert angle < math.radians(1.0)
