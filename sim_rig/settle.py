"""When the arm has come to rest, judged from its published states as a settling driver judges it.

`services/arm/backends/sim.py` ends a move once the joints are slower than `still_rad_s` on two state
samples in a row; a driver of a real arm does the same. The rig watches the samples it publishes with
that rule, so in fast mode the gel can send a frame on exactly the sample where the driver's wait ends.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass
class SettleWatch:
    still_rad_s: float
    samples: int = 2
    _run: int = 0

    def sample(self, joint_velocity: Sequence[float]) -> bool:
        """Take one published state's joint velocities; True on the sample that completes a rest."""
        at_rest = max((abs(v) for v in joint_velocity), default=0.0) < self.still_rad_s
        self._run = self._run + 1 if at_rest else 0
        return self._run == self.samples

    @property
    def settled(self) -> bool:
        return self._run >= self.samples
