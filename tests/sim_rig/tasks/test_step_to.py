"""`step(label)` is `step_to(target)` with the label's target: the closed loop's path (a Pose over the
wire, then `step_to`) reproduces the dataset's path step for step. The experts' success through `step`
is checked in test_packing.py / test_pouring.py."""

from __future__ import annotations

import math

import mink
import numpy as np
import pytest

from schemas.mulsa import TaskReset
from services.core import BadRequest
from services.mulsa.actions import packing_delta, pouring_delta
from sim_rig.tasks import TASKS
from sim_rig.tasks.lockstep import TaskWorld
from sim_rig.tasks.messages import pose_msg, se3_of
from sim_rig.tasks.pouring.task import tilt_of
from sim_rig.tasks.rig import side_grasp_pose

STEPS = 6


def _packing_target(task, label: int) -> mink.SE3:  # noqa: ANN001 - a PackingTask
    target = task.rig.target
    return mink.SE3.from_rotation_and_translation(target.rotation(), target.translation() + packing_delta(label))


def _pouring_target(task, label: int) -> mink.SE3:  # noqa: ANN001 - a PouringTask
    dx, dphi = pouring_delta(label)
    return side_grasp_pose(task.rig.target.translation() + [dx, 0.0, 0.0], tilt_about_y=task.tilt_cmd - dphi)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "variant", "target_of"), [("packing", "left_flat", _packing_target),
                                                            ("pouring", "100", _pouring_target)])
def test_wire_targets_reproduce_the_label_path(name: str, variant: str, target_of) -> None:  # noqa: ANN001
    spec = TASKS[name]
    by_label, by_target = spec.make(variant, 3), spec.make(variant, 3)
    try:
        by_label.reset()
        by_target.reset()
        expert = spec.expert(by_label)
        for _ in range(STEPS):
            label = expert.act()
            a = by_label.step(label)
            b = by_target.step_to(se3_of(pose_msg(target_of(by_target, label))))
            np.testing.assert_allclose(b.observation.pose, a.observation.pose, atol=1e-6)
            assert b.observation.scale_g == pytest.approx(a.observation.scale_g, abs=0.2)
            assert (b.success, b.done) == (a.success, a.done)
        assert by_target.steps == by_label.steps == STEPS
    finally:
        by_label.close()
        by_target.close()


def test_tilt_of_inverts_the_side_grasp() -> None:
    for tilt in (-1.0, 0.0, 0.4, math.radians(100)):
        assert tilt_of(side_grasp_pose(np.zeros(3), tilt_about_y=tilt).rotation().as_matrix()) == pytest.approx(tilt)


@pytest.mark.slow
def test_lockstep_guard_refuses_a_jump_and_does_not_step() -> None:
    world = TaskWorld("packing", 0.005, math.radians(3))
    try:
        world.reset(TaskReset(variant="hard_slanted", seed=0))
        tcp = world.task.rig.tcp_pose()
        with pytest.raises(BadRequest, match="lockstep"):
            world.step_to(mink.SE3.from_rotation_and_translation(tcp.rotation(), tcp.translation() + [0.0, 0.0, 0.01]))
        tilted = mink.SO3.from_y_radians(math.radians(5)) @ tcp.rotation()
        with pytest.raises(BadRequest, match="lockstep"):
            world.step_to(mink.SE3.from_rotation_and_translation(tilted, tcp.translation()))
        assert world.task.steps == 0
        snap = world.step_to(mink.SE3.from_rotation_and_translation(tcp.rotation(), tcp.translation() + [0, 0, -1e-3]))
        assert snap.step == 1 and snap.time_s > 0
    finally:
        world.close()


def test_task_world_builds_its_episodes_on_the_configured_arm() -> None:
    world = TaskWorld("pouring", 0.005, math.radians(3), arm_stiffness=0.3)
    try:
        world.reset(TaskReset(variant="60", seed=0, cup_shift_m=0.005))
        assert world.task.config.sensors.arm_stiffness == 0.3 and world.task.config.cup_shift_m == 0.005
    finally:
        world.close()
    packing = TaskWorld("packing", 0.005, math.radians(3))
    try:
        with pytest.raises(BadRequest, match="no fixed cup"):
            packing.reset(TaskReset(variant="left_flat", seed=0, cup_shift_m=0.005))
    finally:
        packing.close()
