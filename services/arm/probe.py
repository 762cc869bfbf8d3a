"""The TactEx probe, made fast: hover, reference, stepped search for contact, 8 press frames, retract.

TactEx pauses 8 s at every step; here each step waits only until the arm has settled and one fresh
tactile frame (or contact state) taken after that has arrived. Everything is timed on the robot clock.
"""

from __future__ import annotations

import asyncio
import logging

from schemas.arm import PressFrame, PressSequence, Probe
from schemas.base import Pose, Vector3
from services.arm.motion import Motion
from services.arm.safety import ForceLimitExceeded, check_workspace
from services.arm.settings import ArmSettings
from services.arm.tactile_client import TactileClient
from services.core import BadRequest, NotFound

log = logging.getLogger(__name__)


class Prober:
    def __init__(self, motion: Motion, tactile: TactileClient, settings: ArmSettings) -> None:
        self.motion, self.tactile, self.settings = motion, tactile, settings

    def _at(self, command: Probe, z: float) -> Pose:
        return Pose(position=Vector3(x=command.target.x, y=command.target.y, z=z))  # tool_down sets the rotation

    async def _transit(self, target: Pose, *, guarded: bool = True) -> Pose:
        """A move in free air at hover height: transit speed and acceleration, tool down."""
        s = self.settings
        return await self.motion.go(target, s.transit_speed_mps, tool_down=True, guarded=guarded,
                                    accel_mps2=s.transit_accel_mps2)

    def hover_height(self, command: Probe) -> float:
        """The command's hover height, never below the service's safety height (the wire carries every
        field, so a command cannot leave it unset)."""
        return max(command.hover_height_m, self.settings.hover_height_m)

    def check(self, command: Probe) -> None:
        """Refuse before anything moves: the whole vertical path must lie in the box, the press in the gel."""
        deepest_mm = (command.press_frames - 1) * command.step_mm
        if deepest_mm > self.settings.max_press_mm:
            raise BadRequest(f"{command.press_frames} frames {command.step_mm:g} mm apart press {deepest_mm:g} mm past "
                             f"contact, beyond the sensor's limit of {self.settings.max_press_mm:g} mm")
        t = command.target
        check_workspace(self.settings, Vector3(x=t.x, y=t.y, z=t.z + self.hover_height(command)), "hover point")
        check_workspace(self.settings, Vector3(x=t.x, y=t.y, z=self._bottom(command)), "search end")

    def _bottom(self, command: Probe) -> float:
        return max(command.target.z - self.settings.search_below_m, self.settings.workspace_lo[2])

    async def probe(self, command: Probe) -> PressSequence:
        self.check(command)
        s, motion, sensor = self.settings, self.motion, command.sensor
        limit = min(command.max_force_n, s.max_force_n)
        hover = self._at(command, command.target.z + self.hover_height(command))
        here = motion.tcp().position
        if here.z < hover.position.z - 1e-3:  # rise first: a straight line from low down could sweep objects
            await self._transit(Pose(position=Vector3(x=here.x, y=here.y, z=hover.position.z)))
        await self._transit(hover)
        started = motion.driver.now()
        # One frame at hover is both the press's reference and the one contact is judged against: the frame
        # sent on the settling sample, so neither waits for the stream's next (fast mode: 10 Hz at rest).
        reference = PressFrame(frame=await self.tactile.frame_after(sensor, motion.driver.now()), tcp=motion.tcp(),
                               depth_mm=0.0)
        await self.tactile.set_reference(sensor, after_t=reference.frame.stamp.t)
        motion.force.tare()  # the free gel's reading is the zero of the force limit
        try:
            contact_z, contact_pose = await self._search(command, limit)
            frames = await self._press(command, contact_z, limit)
        except asyncio.CancelledError:
            raise  # a Stop or an e-stop: whoever cancelled has halted the arm; do not move it
        except Exception:
            try:  # back straight off the object before reporting
                await self._transit(hover, guarded=False)
            except Exception:
                log.exception("retract after a failed probe failed")
            raise
        finally:
            motion.force.untare()
        await self._transit(hover, guarded=False)  # retract
        return PressSequence(sensor=sensor, reference=reference, frames=frames, contact_pose=contact_pose,
                             duration_s=motion.driver.now() - started)

    async def _search(self, command: Probe, limit: float) -> tuple[float, Pose]:
        """Fast down to just above the target (at transit speed to `descent_slow_m` above the search start, then
        at descent speed), then search steps until the contact state says contact or the wrist force passes
        `contact_force_n` (each step is a guarded move: it halts where the force trips). A force over that
        on the transit-speed part fails the probe: the object is far taller than where it was aimed. Contact
        on the very first step means the search began pressed in, at an unknown depth: it starts again once,
        `search_backoff_m` higher."""
        s, motion = self.settings, self.motion
        above = s.search_above_m if command.search_above_m is None else command.search_above_m
        start = command.target.z + min(above, self.hover_height(command))
        if motion.tcp().position.z - start > s.descent_slow_m + 1e-4:  # most of the way down at transit speed
            # at the driver's working acceleration, not the transit one: an object far taller than aimed at is
            # met at the speed it always was (at 2 m/s² the Shore 95 cube of test_probe_descent slid 2.1 mm)
            await motion.go(self._at(command, start + s.descent_slow_m), s.transit_speed_mps, tool_down=True,
                            max_force_n=min(s.contact_force_n, limit))
        z, tcp, first = await self._steps(command, start, limit)
        if first:
            start = min(start + s.search_backoff_m, command.target.z + self.hover_height(command))
            log.debug("contact on the first search step: searching again from higher up", extra={"z": start})
            await motion.go(self._at(command, start), s.descent_speed_mps, tool_down=True, guarded=False)
            z, tcp, _ = await self._steps(command, start, limit)
        return z, tcp

    async def _steps(self, command: Probe, start: float, limit: float) -> tuple[float, Pose, bool]:
        """Search steps from `start` down: z and pose of the first in contact, and whether that was the first."""
        s, motion = self.settings, self.motion
        z, speed, bottom = start, s.descent_speed_mps, self._bottom(command)
        while True:
            try:
                tcp = await motion.go(self._at(command, z), speed, tool_down=True,
                                      max_force_n=min(s.contact_force_n, limit))
            except ForceLimitExceeded:
                tcp = motion.tcp()
                log.debug("contact by force", extra={"z": round(tcp.position.z, 5), "force_n": motion.force.force_n()})
                return tcp.position.z, tcp, z == start
            state = await self.tactile.contact_after(command.sensor, motion.driver.now())
            log.debug("search step", extra={"z": round(z, 5), "ssim": round(state.ssim, 4), "t": motion.driver.now(),
                                            "displacement_px": round(state.marker_displacement_px, 2),
                                            "force_n": round(motion.force.force_n(), 2)})
            if state.in_contact:
                log.debug("contact by the gel", extra={"z": round(z, 5)})
                return z, tcp, z == start
            z -= s.search_step_mm / 1000
            speed = s.search_speed_mps
            if z < bottom - 1e-9:
                raise NotFound(f"no contact within travel: searched {command.sensor} from "
                               f"z = {start:.3f} m down to {bottom:.3f} m",
                               details={"reason": "no_contact", "bottom_m": bottom})

    async def _press(self, command: Probe, contact_z: float, limit: float) -> list[PressFrame]:
        """The frame at contact, then one every `step_mm` deeper; never past the gel's limit."""
        motion, frames = self.motion, []
        for i in range(command.press_frames):
            depth_mm = i * command.step_mm
            # i = 0 too: a force-halted search step holds a command a little deeper than where it tripped
            tcp = await motion.go(self._at(command, contact_z - depth_mm / 1000), self.settings.press_speed_mps,
                                  tool_down=True, max_force_n=limit)
            frame = await self.tactile.frame_after(command.sensor, motion.driver.now())
            log.debug("press frame", extra={"depth_mm": depth_mm, "t": motion.driver.now(),
                                            "force_n": round(motion.force.force_n(), 2)})
            frames.append(PressFrame(frame=frame, tcp=tcp, depth_mm=depth_mm))
        return frames
