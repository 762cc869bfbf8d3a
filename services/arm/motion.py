"""Motion primitives on a driver: move_to, home, delta_step, each checked and force-guarded."""

from __future__ import annotations

import asyncio
import contextlib

from schemas.arm import DeltaStep, MoveTo
from schemas.base import Pose, Vector3
from services.arm.backends.base import ArmDriver
from services.arm.geometry import angle_between, as_quaternion, as_tuple, axis_angle, distance, qmul
from services.arm.safety import ForceGuard, ForceLimitExceeded, check_workspace, clip_speed
from services.arm.settings import ArmSettings
from services.core import BadRequest, ServiceUnavailable


class Motion:
    def __init__(self, driver: ArmDriver, settings: ArmSettings, force: ForceGuard) -> None:
        self.driver, self.settings, self.force = driver, settings, force
        # The last delta step's target. Consecutive steps add up on it, as a Cartesian controller's
        # setpoint does (and as the demonstrations were recorded): pressed against a contact the TCP lags
        # its setpoint, and steps taken from the measured TCP would never push harder.
        self.setpoint: Pose | None = None

    def tcp(self) -> Pose:
        if self.driver.latest is None:
            raise ServiceUnavailable("the arm has not reported its state yet")
        return self.driver.latest.tcp

    async def go(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                 max_force_n: float | None = None, guarded: bool = True, accel_mps2: float | None = None) -> Pose:
        """One checked move: inside the box, speed capped, aborted (and halted) over the force limit.

        `guarded=False` is for backing straight off a contact: that lowers the force, and a guard still
        tripped by the press would pin the gel against the object."""
        check_workspace(self.settings, target.position)
        self.setpoint = None  # any other motion ends a delta stream; delta_step sets it again
        limit = min(max_force_n or self.settings.max_force_n, self.settings.max_force_n)
        move = asyncio.ensure_future(self.driver.move(target, clip_speed(self.settings, speed_mps),
                                                      tool_down=tool_down, accel_mps2=accel_mps2))
        watch = asyncio.ensure_future(self.force.wait_over(limit) if guarded else asyncio.Event().wait())
        try:
            await asyncio.wait({move, watch}, return_when=asyncio.FIRST_COMPLETED)
            if not move.done():
                move.cancel()
                await self.driver.halt(emergency=False)
                raise ForceLimitExceeded(f"wrist force {watch.result():.1f} N over the limit {limit:g} N: move aborted",
                                         details={"force_n": watch.result(), "limit_n": limit})
            return move.result()
        finally:
            for task in (move, watch):
                task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await move

    async def move_to(self, command: MoveTo) -> Pose:
        return await self.go(command.pose, command.speed_mps)

    async def home(self) -> Pose:
        self.setpoint = None
        return await self.driver.home()

    def delta_target(self, step: DeltaStep) -> Pose:
        """The MULSA action relative to the current TCP (or the delta stream's setpoint): translate in the
        base frame, yaw about the base z axis, `drot` about the tool-frame pouring axis (settings)."""
        limit_m, limit_rad = self.settings.max_delta_m, self.settings.max_delta_rad
        for name in ("dx_m", "dy_m", "dz_m"):
            if abs(getattr(step, name)) > limit_m:
                raise BadRequest(f"{name} = {getattr(step, name):g} m exceeds the delta limit {limit_m:g} m")
        for name in ("dyaw_rad", "drot_rad"):
            if abs(getattr(step, name)) > limit_rad:
                raise BadRequest(f"{name} = {getattr(step, name):g} rad exceeds the delta limit {limit_rad:g} rad")
        now = self.tcp()
        if (self.setpoint is not None and distance(self.setpoint, now) <= self.settings.delta_track_m
                and angle_between(self.setpoint, now) <= self.settings.delta_track_rad):
            now = self.setpoint
        p = now.position
        q = qmul(axis_angle((0.0, 0.0, 1.0), step.dyaw_rad),
                 qmul(as_tuple(now.orientation), axis_angle(self.settings.pour_axis, step.drot_rad)))
        return Pose(position=Vector3(x=p.x + step.dx_m, y=p.y + step.dy_m, z=p.z + step.dz_m),
                    orientation=as_quaternion(q))

    async def delta_step(self, step: DeltaStep) -> Pose:
        target = self.delta_target(step)
        reached = await self.go(target, self.settings.speed_mps)
        self.setpoint = target
        return reached
