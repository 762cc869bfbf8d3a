"""The Cartesian controller reaches table-top targets within 1 mm and refuses what it cannot do, typed."""

from __future__ import annotations

import math

import mink
import mujoco
import numpy as np
import pytest

from sim_rig.control import CartesianController, TrapezoidProfile, UnreachableError, WorkspaceError, tool_down
from sim_rig.robots import ROBOTS, load_spec

PREFIX = "arm/"


def _rig(name: str, base_pos: tuple[float, float, float] = (0.0, 0.0, 0.75),
         base_yaw: float = 0.0) -> tuple[mujoco.MjModel, mujoco.MjData, CartesianController]:
    """The arm attached to a table frame with a name prefix, as a scene builder would do it."""
    scene = mujoco.MjSpec()
    scene.option.timestep = 0.001
    scene.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    scene.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1])
    table = scene.worldbody.add_body(name="table", pos=list(base_pos))
    table.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.6, 0.8, 0.02], pos=[0.2, 0, -0.02])
    frame = table.add_frame(quat=[math.cos(base_yaw / 2), 0, 0, math.sin(base_yaw / 2)])
    scene.attach(load_spec(name), prefix=PREFIX, frame=frame)
    model = scene.compile()
    data = mujoco.MjData(model)
    info = ROBOTS[name]
    for joint, q in zip(info.joint_names(PREFIX), info.home, strict=True):
        data.joint(joint).qpos = q
    mujoco.mj_forward(model, data)
    return model, data, CartesianController(model, data, name, prefix=PREFIX)


def _run(model: mujoco.MjModel, data: mujoco.MjData, ctrl: CartesianController, timeout: float = 12.0) -> float:
    """Tick the controller and physics until the move is done; returns the peak measured site speed."""
    site = ctrl.info.site_name(prefix=PREFIX)
    previous, peak = data.site(site).xpos.copy(), 0.0
    end = data.time + timeout
    while not ctrl.done:
        assert data.time < end, "move did not finish"
        ctrl.step()
        for _ in range(ctrl.substeps):
            mujoco.mj_step(model, data)
        peak = max(peak, float(np.linalg.norm(data.site(site).xpos - previous)) / ctrl.control_dt)
        previous = data.site(site).xpos.copy()
    return peak


def test_trapezoid_profile_respects_its_limits_and_ends_at_rest() -> None:
    for speed, accel in [(0.5, 1.0), (5.0, 2.0)]:  # cruising, and triangular (never reaches `speed`)
        profile = TrapezoidProfile(speed, accel)
        t = np.linspace(0, profile.duration, 2001)
        s = np.array([profile(x) for x in t])
        v = np.gradient(s, t)
        assert s[0] == 0 and s[-1] == pytest.approx(1.0) and np.all(np.diff(s) >= -1e-12)
        assert v.max() <= speed * 1.001 and abs(v[-1]) < 1e-2 and abs(v[0]) < 1e-2
        assert np.abs(np.gradient(v, t)[5:-5]).max() <= accel * 1.05
    assert TrapezoidProfile(0.5, 1.0).duration == pytest.approx(1 / 0.5 + 0.5 / 1.0)
    assert TrapezoidProfile(5.0, 2.0).duration == pytest.approx(2 * math.sqrt(1 / 2.0))


def test_ufactory_reaches_twenty_table_top_targets_within_a_millimetre() -> None:
    model, data, ctrl = _rig("ufactory_850")
    rng = np.random.default_rng(3)
    limit = ctrl.limits.linear_speed
    errors = []
    for _ in range(22):
        target = [rng.uniform(0.15, 0.65), rng.uniform(-0.3, 0.3), rng.uniform(0.0, 0.10)]
        ctrl.move_to(tool_down(target))
        peak = _run(model, data, ctrl)
        assert ctrl.error is None and ctrl.settled, f"{np.round(target, 3)}: {ctrl.error}"
        assert peak <= 1.1 * limit, f"site moved at {peak:.3f} m/s, limit {limit} m/s"
        # Measure in the simulation itself: world site position against the target mapped to the world.
        world_target = ctrl.base_pose().apply(np.asarray(target))
        errors.append(float(np.linalg.norm(data.site(PREFIX + "tcp").xpos - world_target)))
    assert max(errors) <= 1e-3, f"worst {max(errors) * 1e3:.3f} mm"


def test_ufactory_reaches_the_tactex_object_region_beside_it_on_a_turned_base() -> None:
    model, data, ctrl = _rig("ufactory_850", base_pos=(0.3, -0.2, 0.75), base_yaw=0.6)
    rng = np.random.default_rng(4)
    for _ in range(6):
        target = np.array([rng.uniform(-0.30, 0.10), rng.uniform(-0.65, -0.30), rng.uniform(0.01, 0.08)])
        world = ctrl.base_pose().apply(target)
        ctrl.move_to(ctrl.base_pose() @ tool_down(target), frame="world")
        _run(model, data, ctrl)
        assert ctrl.error is None and ctrl.settled
        assert np.linalg.norm(data.site(PREFIX + "tcp").xpos - world) <= 1e-3


def test_targets_outside_the_workspace_raise_before_anything_moves() -> None:
    model, data, ctrl = _rig("ufactory_850")
    q, command = ctrl.measured_q(), data.ctrl.copy()
    workspace = ctrl.info.workspace
    for outside in ([0.9, 0.0, 0.1], [0.3, 0.0, -0.02], [0.0, -0.85, 0.2], [0.6, 0.6, 0.1], [0.3, 0.0, 0.95],
                    [0.02, 0.0, 0.05]):  # beyond reach, under the table top, too high, in the base column
        assert not workspace.contains(np.array(outside))
        with pytest.raises(WorkspaceError) as caught:
            ctrl.move_to(tool_down(outside))
        np.testing.assert_allclose(caught.value.position, outside)
    assert ctrl.done and ctrl.error is None
    np.testing.assert_array_equal(data.ctrl, command)
    for _ in range(200):  # idle: holds position
        ctrl.step()
        for _ in range(ctrl.substeps):
            mujoco.mj_step(model, data)
    assert np.abs(ctrl.measured_q() - q).max() < 1e-6


def test_unreachable_targets_inside_the_box_raise_unreachable_before_moving() -> None:
    model, data, ctrl = _rig("ufactory_850")
    command = data.ctrl.copy()
    too_high_that_far_out = tool_down([0.55, 0.55, 0.75])
    tool_pointing_up = mink.SE3.from_rotation_and_translation(mink.SO3.identity(), np.array([0.5, 0.0, 0.05]))
    for pose in (too_high_that_far_out, tool_pointing_up):
        assert ctrl.info.workspace.contains(pose.translation())
        with pytest.raises(UnreachableError):
            ctrl.move_to(pose)
    np.testing.assert_array_equal(data.ctrl, command)
    assert ctrl.done


def test_a_bare_position_keeps_the_orientation_and_joint_moves_return_home() -> None:
    model, data, ctrl = _rig("ufactory_850")
    before = ctrl.site_pose().rotation().as_matrix()
    ctrl.move_to([0.45, 0.15, 0.12])
    _run(model, data, ctrl)
    assert ctrl.settled
    np.testing.assert_allclose(ctrl.site_pose().rotation().as_matrix(), before, atol=2e-3)
    ctrl.move_joints()
    _run(model, data, ctrl)
    assert ctrl.settled and np.abs(ctrl.measured_q() - ctrl.info.home).max() < 1e-3


def test_panda_reaches_table_top_targets_within_a_millimetre() -> None:
    model, data, ctrl = _rig("franka_panda")
    rng = np.random.default_rng(5)
    for _ in range(6):
        target = [rng.uniform(0.35, 0.65), rng.uniform(-0.3, 0.3), rng.uniform(0.02, 0.25)]
        ctrl.move_to(tool_down(target))
        _run(model, data, ctrl)
        assert ctrl.error is None and ctrl.settled, f"{np.round(target, 3)}: {ctrl.error}"
        assert ctrl.site_error()[0] <= 1e-3


def test_refusals_survive_pickling() -> None:
    """Dataset workers raise them in another process; the pool must rebuild them to report them."""
    import pickle

    workspace = ROBOTS["ufactory_850"].workspace
    outside = pickle.loads(pickle.dumps(WorkspaceError("arm", np.array([2.0, 0.0, 0.1]), workspace)))
    assert isinstance(outside, WorkspaceError) and "outside the workspace" in str(outside)
    stuck = pickle.loads(pickle.dumps(UnreachableError("arm", "did not converge", 0.002, 0.1)))
    assert isinstance(stuck, UnreachableError) and str(stuck).startswith("arm: did not converge (left 2.00 mm")


def test_the_lean_ik_step_and_pose_error_give_mink_s_numbers_bit_for_bit() -> None:
    from sim_rig.control.cartesian import _pose_error, _solve_ik

    model, data, ctrl = _rig("ufactory_850")
    config, tasks, limits = ctrl._config, [ctrl._frame, ctrl._posture], ctrl._ik_limits
    rng = np.random.default_rng(0)
    home = ctrl.site_pose(measured=False)
    for _ in range(50):  # targets around home, some far enough to meet the velocity limits
        offset = mink.SE3.from_rotation_and_translation(mink.SO3.exp(rng.normal(size=3) * 0.2),
                                                        rng.normal(size=3) * rng.choice([1e-4, 1e-2, 0.2]))
        ctrl._frame.set_target(home @ offset)
        ctrl._posture.set_target(config.q)
        ours = _solve_ik(config, tasks, ctrl.control_dt, "daqp", damping=1e-4, limits=limits)
        theirs = mink.solve_ik(config, tasks, ctrl.control_dt, "daqp", damping=1e-4, limits=limits)
        assert np.array_equal(ours, theirs)
        config.integrate_inplace(ours, ctrl.control_dt)
        actual, target = config.get_transform_frame_to_world(ctrl.site, "site"), home @ offset
        dist = float(np.linalg.norm(actual.translation() - target.translation()))
        angle = float(np.linalg.norm((target.rotation().inverse() @ actual.rotation()).log()))
        assert _pose_error(actual, target) == (dist, angle)
    assert _pose_error(home, home) == (0.0, 0.0)
