"""The `sim` backend: drives the rig's arm through RIG_ARM_MOVE / RIG_ARM_STOP, reads RIG_ARM_STATE.

The rig answers a move once its controller has settled to 0.2 mm; pressed into an object the arm
stays a few tenths of a millimetre off (its compliance) and the rig waits out a 1.5 s settle timeout.
A real driver judges "settled" itself, so this one does: the move's profile time has passed and the
joints are at rest for two state samples in a row. Then the next move may start at once.
"""

from __future__ import annotations

import asyncio
import contextlib
import math

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import Pose
from schemas.rig import RigArmMove, RigArmStop
from schemas.topics import RIG_ARM_MOVE, RIG_ARM_STATE, RIG_ARM_STOP
from services.arm.backends.base import ArmDriver
from services.arm.geometry import distance
from services.arm.settings import ArmSettings
from services.core import Cancelled, Node


class SimConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ARM_SIM_", extra="ignore")

    accel_mps2: float = Field(1.0, gt=0, description="the rig controller's working TCP acceleration")
    still_rad_s: float = Field(2e-3, gt=0, description="joints slower than this count as at rest")
    # At the rig's default 0.3 the move home from an object ~100° round the base took ~2 s of simulated time,
    # once per analysis job.
    home_speed_scale: float = Field(0.6, gt=0, le=1.0, description="the joint move home: its speed and "
                                    "acceleration as a fraction of each joint's limits (uFactory 850: 180°/s)")
    move_timeout_s: float = Field(60.0, gt=0, description="wall seconds a rig move may take")
    start_timeout_s: float = Field(30.0, gt=0)


def profile_s(distance_m: float, speed: float, accel: float) -> float:
    """Duration of a trapezoidal (or triangular) speed profile over `distance_m`."""
    if distance_m <= 0:
        return 0.0
    if speed * speed / accel >= distance_m:
        return 2 * math.sqrt(distance_m / accel)
    return distance_m / speed + speed / accel


class SimDriver(ArmDriver):
    def __init__(self, node: Node, settings: ArmSettings, config: SimConfig) -> None:
        super().__init__()
        self.node, self.settings, self.config = node, settings, config
        self._states = node.subscribe(RIG_ARM_STATE, arm=settings.arm)
        self._reader: asyncio.Task | None = None

    async def start(self) -> None:
        self._reader = asyncio.create_task(self._read())
        await self.first_state(self.config.start_timeout_s, f"the rig (RIG_ARM_STATE, arm {self.settings.arm!r})")

    async def _read(self) -> None:
        async for state in self._states:
            self._got_state(state)

    async def move(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                   accel_mps2: float | None = None) -> Pose:
        start = self.latest
        assert start is not None
        accel = accel_mps2 or self.config.accel_mps2
        expected = profile_s(distance(start.tcp, target), speed_mps, accel)
        request = RigArmMove(pose=target, tool_down=tool_down, speed_mps=speed_mps, accel_mps2=accel,
                             timeout_s=self.config.move_timeout_s)
        return await self._run(request, start.stamp.t + expected)

    async def home(self) -> Pose:
        request = RigArmMove(joints=list(self.settings.home_joints_rad), joint_speed_scale=self.config.home_speed_scale,
                             timeout_s=self.config.move_timeout_s)
        return await self._run(request, None)

    async def _run(self, request: RigArmMove, settle_after: float | None) -> Pose:
        call = asyncio.ensure_future(self.node.call(RIG_ARM_MOVE, request, arm=self.settings.arm,
                                                    timeout=self.config.move_timeout_s + 1.0))
        call.add_done_callback(_retrieve)  # a move cut short by the next one answers into the void
        try:
            still = 0
            while True:
                waiter = asyncio.ensure_future(self.next_state())
                await asyncio.wait({call, waiter}, return_when=asyncio.FIRST_COMPLETED)
                waiter.cancel()
                if call.done():
                    result = call.result()  # the rig's own end of the move, or its typed error
                    if not result.completed:  # stopped by someone else: not where it was asked to go
                        raise Cancelled("the rig's arm was stopped before the move ended")
                    return result.tcp
                state = self.latest
                assert state is not None
                at_rest = max((abs(v) for v in state.joints.velocity), default=0.0) < self.config.still_rad_s
                still = still + 1 if settle_after is not None and state.stamp.t >= settle_after and at_rest else 0
                if still >= 2:
                    return state.tcp
        except asyncio.CancelledError:
            call.cancel()
            raise

    async def halt(self, emergency: bool) -> None:
        await self.node.call(RIG_ARM_STOP, RigArmStop(), arm=self.settings.arm)

    async def release(self) -> None:
        return  # the rig's controller holds still after a stop and takes the next move as it comes

    async def close(self) -> None:
        if self._reader is not None:
            self._reader.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._reader


def _retrieve(future: asyncio.Future) -> None:
    if not future.cancelled():
        future.exception()
