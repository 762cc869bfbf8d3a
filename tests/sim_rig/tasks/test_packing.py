"""Packing on the rig: the scripted expert seats the peg on every base; the table camera cannot see the
bump once the peg is over the pocket; contact shows in the streams."""

from __future__ import annotations

import numpy as np
import pytest

from services.arm.settings import ArmSettings
from services.mulsa.actions import packing_label
from sim_rig.tasks import TASKS, task_config
from sim_rig.tasks.packing import BASE_KINDS, PackingExpert, PackingTask
from sim_rig.tasks.packing.task import GRIP_BELOW_TOP_M, PEG_HALF_HEIGHT_M
from sim_rig.tasks.rig import tool_down_pose
from sim_rig.world import CAMERA_NAME


def _run(kind: str, seed: int) -> tuple[PackingTask, list]:
    task = PackingTask(kind, seed)
    task.reset()
    expert = PackingExpert(task)
    results = []
    while True:
        result = task.step(expert.act())
        results.append(result)
        if result.done:
            return task, results


@pytest.mark.slow
@pytest.mark.parametrize("kind", BASE_KINDS)
def test_expert_seats_the_peg_on_every_base(kind: str) -> None:
    for seed in (0, 1):
        task, results = _run(kind, seed)
        try:
            assert results[-1].success, f"{kind} seed {seed}: peg stopped {task.peg_bottom_z() - task.floor_z:.4f} m up"
            touched = [r.info["bump_force_n"] for r in results]
            assert max(touched) > 0.3  # the peg met the bump: the expert reacts to contact, not to foresight
            x, y = task.peg_in_base()
            axis, value = task.geometry.clear_centre(0.02, margin_m=0.0)
            if kind == "hard_slanted":
                assert x <= value + 1e-4  # backed off the slope, in along the back wall
            elif kind == "back_flat":
                assert x >= value - 1e-4
            elif kind == "left_flat":
                assert y <= value + 1e-4
            assert task.peg_tilt_deg() < 5.0
            assert len(results) < task.config.max_steps
        finally:
            task.close()


def _table_frame(kind: str, dx: float, height: float) -> np.ndarray:
    """Table camera with the peg placed (no stepping, so every base gets the same peg pose)."""
    task = PackingTask(kind, 0)
    bx, by = task.config.base_xy
    tcp = tool_down_pose([bx + dx, by, task.rim_z + height + 2 * PEG_HALF_HEIGHT_M - GRIP_BELOW_TOP_M])
    task.rig.place(tcp, np.array([0.0, 0.0, -(PEG_HALF_HEIGHT_M - GRIP_BELOW_TOP_M)]),
                   np.array([1.0, 0.0, 0.0, 0.0]), opening_m=0.04)
    frame = task.rig.render(CAMERA_NAME).astype(int)
    task.close()
    return frame


@pytest.mark.slow
def test_table_camera_cannot_see_the_bump_under_the_peg() -> None:
    """With the peg over the pocket every base looks the same to the table camera; with the peg away
    the back bump shows (so the camera could see it, were it not hidden)."""
    over = {kind: _table_frame(kind, 0.0, -0.003) for kind in BASE_KINDS}
    for kind in BASE_KINDS[1:]:
        assert (np.abs(over[kind] - over["hard_slanted"]) > 8).mean() < 5e-4, kind
    away = {kind: _table_frame(kind, -0.10, 0.08) for kind in ("hard_slanted", "back_flat")}
    assert (np.abs(away["back_flat"] - away["hard_slanted"]) > 8).mean() > 1e-3


def test_registry_lists_both_tasks() -> None:
    assert TASKS.names() == ["packing", "pouring"]
    assert TASKS["packing"].num_actions == 27 and TASKS["packing"].variants == BASE_KINDS
    with pytest.raises(KeyError, match="unknown MULSA task"):
        TASKS["stacking"]


def test_bad_base_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown base"):
        PackingTask("round_bump")


def test_softened_servos_scale_stiffness_and_keep_the_damping_ratio() -> None:
    stiff, soft = PackingTask("left_flat", 0), PackingTask("left_flat", 0, task_config("packing", 0.3))
    try:
        act = soft.rig._act
        kp, kv = stiff.rig.model.actuator_gainprm[act, 0], -stiff.rig.model.actuator_biasprm[act, 2]
        np.testing.assert_allclose(soft.rig.model.actuator_gainprm[act, 0], 0.3 * kp)
        np.testing.assert_allclose(-soft.rig.model.actuator_biasprm[act, 1], 0.3 * kp)
        np.testing.assert_allclose(-soft.rig.model.actuator_biasprm[act, 2], np.sqrt(0.3) * kv)
        gripper = soft.rig._gripper  # the grip keeps its 20 N
        assert soft.rig.model.actuator_gainprm[gripper, 0] == stiff.rig.model.actuator_gainprm[gripper, 0]
    finally:
        stiff.close()
        soft.close()
    with pytest.raises(ValueError, match="no config field"):
        task_config("packing", 0.3, cup_shift_m=0.005)
    assert task_config("pouring", 0.5, cup_shift_m=0.005).sensors.arm_stiffness == 0.5


def _late_peak_force(stiffness: float, late_steps: int = 1) -> tuple[bool, float]:
    """Expert on the hard slope that keeps pushing down LATE_STEPS after the touch: success, peak wrist force."""
    task = PackingTask("hard_slanted", 0, task_config("packing", stiffness))
    task.reset()
    expert = PackingExpert(task)
    peak, late = 0.0, late_steps
    try:
        while True:
            action = expert.act()
            if expert.touched and late > 0:
                action, late = packing_label(1, 1, 0), late - 1  # push on down
            result = task.step(action)
            peak = max(peak, float(np.linalg.norm(task.rig.held_wrench()[0])))
            if result.done:
                return bool(result.success), peak
    finally:
        task.close()


@pytest.mark.slow
def test_a_compliant_arm_leaves_a_late_reaction_under_the_force_limit() -> None:
    limit = ArmSettings().max_force_n
    stiff_ok, stiff_peak = _late_peak_force(1.0)
    soft_ok, soft_peak = _late_peak_force(0.3)
    assert stiff_ok and soft_ok
    assert stiff_peak > limit > 1.5 * soft_peak  # measured 34.4 N and 16.8 N
