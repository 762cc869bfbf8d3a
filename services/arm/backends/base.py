"""What the service needs from an arm backend: blocking moves, an immediate halt, a state stream."""

from __future__ import annotations

import asyncio
from abc import ABC, abstractmethod
from collections.abc import Callable

from schemas.arm import ArmState
from schemas.base import Pose
from services.core import ServiceUnavailable
from services.core.waiting import within


class ArmDriver(ABC):
    """One arm. `move` returns once the arm has settled at the target (the reached TCP pose)."""

    def __init__(self) -> None:
        self.on_state: Callable[[ArmState], None] = lambda state: None
        self.latest: ArmState | None = None
        self._new_state = asyncio.Event()

    # --- the hardware boundary -----------------------------------------------------------------
    @abstractmethod
    async def start(self) -> None:
        """Connect; raise ServiceUnavailable naming what is missing (SDK, robot, rig)."""

    @abstractmethod
    async def move(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                   accel_mps2: float | None = None) -> Pose:
        """Straight-line TCP move; `tool_down` ignores the orientation and points the tool down; `accel_mps2`
        None is the driver's working acceleration."""

    @abstractmethod
    async def home(self) -> Pose:
        """Joint move to the home configuration."""

    @abstractmethod
    async def halt(self, emergency: bool) -> None:
        """Stop now; `emergency` is the e-stop (a real arm then needs `release` to move again)."""

    @abstractmethod
    async def release(self) -> None:
        """Make the arm movable again after an e-stop."""

    @abstractmethod
    async def close(self) -> None:
        """Disconnect."""

    # --- state ---------------------------------------------------------------------------------
    def now(self) -> float:
        """Robot time (s): the stamp of the newest state (simulated time on the rig)."""
        return self.latest.stamp.t if self.latest is not None else 0.0

    def _got_state(self, state: ArmState) -> None:
        self.latest = state
        self._new_state.set()
        self._new_state = asyncio.Event()  # waiters hold the old event; the next state gets a fresh one
        self.on_state(state)

    async def next_state(self) -> ArmState:
        await self._new_state.wait()
        assert self.latest is not None
        return self.latest

    async def first_state(self, timeout_s: float, what: str) -> ArmState:
        try:
            return self.latest or await within(self.next_state(), timeout_s)
        except TimeoutError:
            raise ServiceUnavailable(f"no arm state from {what} within {timeout_s:g} s") from None
