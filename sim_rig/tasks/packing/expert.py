"""Scripted packing expert on privileged state, following the human policy of MULSA §4.1.

Align the peg over the pocket centre, push down, and react only when the peg touches the bump (as the
human operators did, who saw just the sensor streams): on the hard slope back off (−x) while the slope
is felt and push down again once free, so the peg steps down the slope and in along the back wall; on
the soft slope keep pushing through the sponge; on a flat bump move away from it (+x for the back bump,
−y for the left one), then push down. A peg that drifts off the centre before the bump is aligned again.

The hard slope is the one bump a sideways move leaves at once: backing off by the privileged x (up to
nine steps in free air after a one-step touch) asks a policy for a memory that its history, one frame
every 0.5 s, does not hold. Reacting to the felt contact keeps every back-off step in touch.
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
    # Recorded in dataset cards. 2 (2026-12-24): the hard slope is backed off while felt, not by x.
    VERSION = 2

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
        in_contact = t.bump_force_n() > CONTACT_N
        self.touched = self.touched or in_contact
        if not self.touched or t.geometry.soft:
            return packing_label(1, 1, 0)
        if t.geometry.kind == "hard_slanted":
            return packing_label(0, 1, 1) if in_contact else packing_label(1, 1, 0)
        axis, value = t.geometry.clear_centre(PEG_RADIUS_M)
        if t.geometry.kind == "back_flat" and x < value:
            return packing_label(2, 1, 1)
        if t.geometry.kind == "left_flat" and y > value:
            return packing_label(1, 0, 1)
        return packing_label(1, 1, 0)
