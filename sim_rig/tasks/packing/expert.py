"""Scripted packing expert on privileged state, following the human policy of MULSA §4.1.

Align the peg over the pocket centre, push down, and react only when the peg touches the bump (as the
human operators did, who saw just the sensor streams): on the hard slope back off (−x) and insert
along the back wall; on the soft slope keep pushing through the sponge; on a flat bump move away from
it (+x for the back bump, −y for the left one), then push down. A peg that drifts off the centre before
the bump is aligned again.
"""

from __future__ import annotations

from services.mulsa.actions import packing_label
from sim_rig.tasks.packing.task import PEG_RADIUS_M, PackingTask

ALIGN_TOL_M = 0.16e-3  # half an x/y step
REALIGN_M = 1.0e-3  # before the bump, a drift this large is aligned again (as an operator would)
CONTACT_N = 0.3


def _toward(error: float) -> int:
    """Index of the move that reduces `error` (target − current), 1 (stay) inside the tolerance."""
    if error > ALIGN_TOL_M:
        return 2
    if error < -ALIGN_TOL_M:
        return 0
    return 1


class PackingExpert:
    # Recorded in dataset cards. A version 2 that backed off the hard slope only while it was felt was tried
    # on 2026-12-24 (commit 12ecb8c) and not kept: services/mulsa/README.md, "An expert that backs off by feel".
    VERSION = 1

    def __init__(self, task: PackingTask) -> None:
        self.task = task
        self.touched = False  # the peg has met the bump (the human's cue)
        self.aligned = False

    def act(self) -> int:
        t = self.task
        x, y = t.peg_in_base()
        if self.aligned and not self.touched and max(abs(x), abs(y)) > REALIGN_M:
            self.aligned = False  # never in its own episodes; where a policy drove (DAgger labels) it is
        if not self.aligned:
            ix, iy = _toward(-x), _toward(-y)
            self.aligned = ix == 1 and iy == 1
            if not self.aligned:
                return packing_label(ix, iy, 1)
        if t.bump_force_n() > CONTACT_N:
            self.touched = True
        if not self.touched or t.geometry.soft:
            return packing_label(1, 1, 0)
        axis, value = t.geometry.clear_centre(PEG_RADIUS_M)
        if t.geometry.kind == "hard_slanted" and x > value:
            return packing_label(0, 1, 1)
        if t.geometry.kind == "back_flat" and x < value:
            return packing_label(2, 1, 1)
        if t.geometry.kind == "left_flat" and y > value:
            return packing_label(1, 0, 1)
        return packing_label(1, 1, 0)
