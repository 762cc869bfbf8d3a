"""Stage timings: the arm's robot time split into collection and movement, wall time claimed by stages."""

from __future__ import annotations

import time

import pytest

from services.orchestrator.timings import StageClock


def test_arm_time_splits_by_the_press_share_and_compute_counts_in_both_clocks() -> None:
    clock = StageClock()
    with clock.stage("centroid_s"):
        time.sleep(0.02)
    clock.arm(wall_s=1.0, robot_total_s=10.0, robot_press_s=4.0)
    clock.arm(wall_s=0.5, robot_total_s=2.0, robot_press_s=0.0)  # going home: movement only
    timings = clock.finish(objects_pressed=1)
    assert timings.robot.tactile_collection_s == pytest.approx(4.0)
    assert timings.robot.movement_s == pytest.approx(8.0)
    assert timings.wall.tactile_collection_s == pytest.approx(0.4)
    assert timings.wall.movement_s == pytest.approx(1.1)
    assert timings.wall.centroid_s == timings.robot.centroid_s >= 0.02
    parts = ("centroid_s", "tactile_collection_s", "movement_s", "tactile_prediction_s", "rest_s")
    assert timings.robot.total_s == pytest.approx(sum(getattr(timings.robot, p) for p in parts))
    assert timings.objects_pressed == 1
