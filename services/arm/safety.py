"""Safety checks every motion passes: the workspace box, the speed cap, the wrist-force limit."""

from __future__ import annotations

import asyncio
import math

from schemas.base import Vector3
from schemas.sensors import Wrench
from services.arm.settings import ArmSettings
from services.core import BadRequest, Conflict, Subscriber


def check_workspace(settings: ArmSettings, p: Vector3, what: str = "target") -> None:
    """BadRequest naming the limit a position breaks, before anything moves."""
    for axis, value, lo, hi in zip("xyz", (p.x, p.y, p.z), settings.workspace_lo, settings.workspace_hi, strict=True):
        if value < lo:
            raise BadRequest(f"{what} {axis} = {value:.3f} m is below the workspace limit {axis}_min = {lo:.3f} m",
                             details={"axis": axis, "limit": f"{axis}_min", "value": value, "bound": lo})
        if value > hi:
            raise BadRequest(f"{what} {axis} = {value:.3f} m is above the workspace limit {axis}_max = {hi:.3f} m",
                             details={"axis": axis, "limit": f"{axis}_max", "value": value, "bound": hi})


def clip_speed(settings: ArmSettings, speed_mps: float) -> float:
    return min(speed_mps, settings.max_speed_mps)


class ForceLimitExceeded(Conflict):
    """A move was aborted because the wrist force went over the limit."""


class ForceGuard:
    """Latest wrist force from the WRENCH stream, relative to a tare taken when the gel is free."""

    def __init__(self, wrenches: Subscriber[Wrench]) -> None:
        self._wrenches = wrenches
        self._offset = (0.0, 0.0, 0.0)
        self.latest: Wrench | None = None
        self._changed = asyncio.Event()

    async def run(self) -> None:
        async for wrench in self._wrenches:
            self.latest = wrench
            self._changed.set()

    def force_n(self) -> float:
        if self.latest is None:
            return 0.0
        return math.dist(self.latest.force, self._offset)

    def tare(self) -> None:
        """Measure from here: on a real sensor the free reading is not zero (pad weight, drift)."""
        self._offset = self.latest.force if self.latest is not None else (0.0, 0.0, 0.0)

    def untare(self) -> None:
        self._offset = (0.0, 0.0, 0.0)

    async def wait_over(self, limit_n: float) -> float:
        """Return (the force) once a reading exceeds `limit_n`; runs beside a move to abort it."""
        while True:
            force = self.force_n()
            if force > limit_n:
                return force
            self._changed.clear()
            await self._changed.wait()
