"""Stage timings of one analysis job, in wall time and in robot time (the paper's Table 4 breakdown)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

from schemas.analysis import PipelineTimings, StageTimes


class StageClock:
    """Adds up seconds per stage. Compute stages count the same in both clocks; the arm's stages count
    its simulated (robot) time in `robot` and the wall time of its calls, split alike, in `wall`."""

    def __init__(self) -> None:
        self.started = time.perf_counter()
        self.wall = StageTimes()
        self.robot = StageTimes()

    def _add(self, times: StageTimes, stage: str, seconds: float) -> None:
        setattr(times, stage, getattr(times, stage) + max(seconds, 0.0))

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        started = time.perf_counter()
        try:
            yield
        finally:
            elapsed = time.perf_counter() - started
            self._add(self.wall, name, elapsed)
            self._add(self.robot, name, elapsed)

    def arm(self, wall_s: float, robot_total_s: float, robot_press_s: float) -> None:
        """One arm command: `robot_press_s` of its robot time was tactile collection, the rest movement."""
        press = min(robot_press_s, robot_total_s)
        self._add(self.robot, "tactile_collection_s", press)
        self._add(self.robot, "movement_s", robot_total_s - press)
        share = press / robot_total_s if robot_total_s > 0 else 0.0
        self._add(self.wall, "tactile_collection_s", wall_s * share)
        self._add(self.wall, "movement_s", wall_s * (1 - share))

    def finish(self, objects_pressed: int) -> PipelineTimings:
        """Totals; `rest_s` of the wall clock also takes whatever no stage claimed (messaging, events)."""
        wall_total = time.perf_counter() - self.started
        claimed = sum(getattr(self.wall, s) for s in StageTimes.model_fields if s not in ("rest_s", "total_s"))
        self.wall.rest_s = max(wall_total - claimed, 0.0)
        self.robot.rest_s = self.wall.rest_s
        self.wall.total_s = wall_total
        self.robot.total_s = sum(getattr(self.robot, s) for s in StageTimes.model_fields if s != "total_s")
        return PipelineTimings(wall=self.wall, robot=self.robot, objects_pressed=objects_pressed)
