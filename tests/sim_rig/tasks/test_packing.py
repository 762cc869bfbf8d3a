"""Packing on the rig: the scripted expert seats the peg on every base; the table camera cannot see the
bump once the peg is over the pocket; contact shows in the streams."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.tasks import TASKS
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
