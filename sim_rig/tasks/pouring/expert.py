"""Scripted pouring expert on privileged state, following the human policy of MULSA §4.2.

Stage 1: tip the cup (−δφ) and move forward (+δx) until the stream's landing point is over the fixed
cup's centre. Stage 2: once beads flow, stop rotating and hold; tip a little further only when the
flow dies down. Stage 3: stop at the target and retract (+δφ) until the flow has stopped.

The stop is predictive, as a human watching the scale learns to be: each step the expert rolls the
discharge model forward through a retraction started now (the beads in the air, plus what the bed
still sheds while the cup turns back δφ per step) and retracts as soon as that would reach the target.
"""

from __future__ import annotations

from services.mulsa.actions import POURING_DPHI_RAD, POURING_DX_M, pouring_label
from sim_rig.tasks.pouring.task import PouringTask

MIN_FLOW_G_PER_S = 2.5  # below this (expected), tip further


class PouringExpert:
    VERSION = 1  # recorded in dataset cards

    def __init__(self, task: PouringTask) -> None:
        self.task = task
        self.retract = False

    def _align(self) -> int:
        landing, _ = self.task.landing()
        error = float(self.task.cup_xy[0] - landing[0])
        if error > POURING_DX_M / 2:
            return 2
        if error < -POURING_DX_M / 2:
            return 0
        return 1

    def _would_pour_g(self, steps: int) -> float:
        """Grams still landing if the cup starts turning back after `steps` more steps at this tilt."""
        t = self.task
        dt = t.rig.dt
        grams = t.bed.grams
        tilt = t.tilt_cmd
        out = 0.0
        for k in range(400):
            if k >= steps:
                tilt -= POURING_DPHI_RAD
            flow = t.bed.expected_out_g(tilt, dt, grams)
            if flow <= 1e-6 and k >= steps:
                break
            grams -= flow
            out += flow
        return out

    def act(self) -> int:
        t = self.task
        target = t.config.target_g
        if not self.retract:
            # beads in the air and the shed of a retraction one step from now (this action's step included)
            coming = t.landed_g() + t.in_flight_inside_g() + self._would_pour_g(1)
            if coming >= target - 0.5 * t.config.beads.bead_mass_g:
                self.retract = True
        if self.retract:
            return pouring_label(1, 2)
        ix = self._align()
        if ix != 1 and abs(float(t.cup_xy[0] - t.landing()[0][0])) > 2e-3:
            return pouring_label(ix, 1)  # far off: align before tipping
        expected = t.bed.expected_out_g(t.tilt_cmd, t.rig.dt) / t.rig.dt
        iphi = 0 if expected < MIN_FLOW_G_PER_S else 1
        return pouring_label(ix, iphi)
