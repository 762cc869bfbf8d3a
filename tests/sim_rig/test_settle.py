"""SettleWatch: the driver's rule (joints at rest on two samples in a row), reported once per rest."""

from __future__ import annotations

from sim_rig.settle import SettleWatch


def test_a_rest_is_reported_on_its_second_still_sample_only() -> None:
    watch = SettleWatch(still_rad_s=2e-3)
    moving, still = [0.0, 0.05, -0.01], [0.0, 1e-3, -1e-3]
    reports = [watch.sample(v) for v in (moving, still, still, still, moving, still, still)]
    assert reports == [False, False, True, False, False, False, True]
    assert watch.settled


def test_one_fast_joint_is_motion_and_a_new_move_unsettles() -> None:
    watch = SettleWatch(still_rad_s=2e-3)
    for _ in range(3):
        watch.sample([0.0] * 6)
    assert watch.settled
    assert not watch.sample([0.0, 0.0, 0.0, 0.0, 0.0, -0.003])
    assert not watch.settled
