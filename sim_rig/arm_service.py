"""The simulated arm over the bus: move and stop requests, and the state/tactile/wrench/audio streams.

Moves are answered when the controller reports the move over, on the simulated clock: in fast mode
a 2 s move takes a fraction of that in wall time.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable

import numpy as np

from schemas.arm import ArmState, JointState
from schemas.base import Pose, Quaternion, Stamp, Vector3
from schemas.rig import RigArmMove, RigArmMoveResult, RigArmStop
from schemas.sensors import AudioChunk, TactileFrame, Wrench
from services.core import BadRequest, Conflict, RequestTimeout
from services.core.waiting import within
from sim_rig.control.cartesian import tool_down
from sim_rig.control.errors import MotionError
from sim_rig.devices import pad_wrench
from sim_rig.robots import MotionLimits
from sim_rig.world import World


def _pose(position: np.ndarray, wxyz: np.ndarray) -> Pose:
    return Pose(position=Vector3(x=float(position[0]), y=float(position[1]), z=float(position[2])),
                orientation=Quaternion(w=float(wxyz[0]), x=float(wxyz[1]), y=float(wxyz[2]), z=float(wxyz[3])))


def _limits(working: MotionLimits, speed_mps: float | None, accel_mps2: float | None) -> MotionLimits:
    """A move's limits: the request's linear speed and acceleration. One asked faster than the working limits
    also turns that much faster (the controller caps both at the arm's maxima): at the working 1 rad/s, the
    probe's 0.5 m/s transit from home to an object ~100° round the base took ~2 s for the turn alone. Slower
    requests (search and press steps) keep the working rotation limits."""
    speed, accel = speed_mps or working.linear_speed, accel_mps2 or working.linear_accel
    return MotionLimits(speed, accel, working.angular_speed * max(1.0, speed / working.linear_speed),
                        working.angular_accel * max(1.0, accel / working.linear_accel))


class ArmService:
    def __init__(self, world_of: Callable[[], World], arm: str) -> None:
        self._world_of = world_of  # the rig swaps worlds on scene loads: always ask for the current one
        self.arm = arm
        self._waiters: list[tuple[asyncio.Future, float]] = []

    @property
    def world(self) -> World:
        return self._world_of()

    def _controller(self):  # noqa: ANN202 - CartesianController
        if self.world.arm is None:
            raise Conflict("this scene has no arm")
        return self.world.arm.controller

    def tcp(self) -> Pose:
        pose = self._controller().site_pose(measured=True)
        return _pose(pose.translation(), pose.rotation().wxyz)

    async def move(self, request: RigArmMove) -> RigArmMoveResult:
        controller = self._controller()
        self._cut_short()
        try:
            if request.pose is not None:
                p, q = request.pose.position, request.pose.orientation
                target = tool_down([p.x, p.y, p.z]) if request.tool_down else [p.x, p.y, p.z, q.w, q.x, q.y, q.z]
                controller.move_to(target, limits=_limits(controller.limits, request.speed_mps, request.accel_mps2))
            else:
                scale = {} if request.joint_speed_scale is None else {"speed_scale": request.joint_speed_scale}
                controller.move_joints(request.joints, **scale)
        except MotionError as exc:
            raise BadRequest(str(exc), details={"reason": type(exc).__name__}) from exc
        started = self.world.time
        future: asyncio.Future = asyncio.get_running_loop().create_future()
        self._waiters.append((future, started))
        try:
            completed = await within(asyncio.shield(future), request.timeout_s)
        except TimeoutError as exc:
            raise RequestTimeout(f"the move did not end within {request.timeout_s:g} s") from exc
        if controller.error is not None:
            raise BadRequest(str(controller.error), details={"reason": type(controller.error).__name__})
        return RigArmMoveResult(completed=completed, tcp=self.tcp(), duration_s=self.world.time - started)

    def stop(self, _: RigArmStop) -> RigArmMoveResult:
        self._controller().stop()
        self._cut_short()
        return RigArmMoveResult(completed=True, tcp=self.tcp(), duration_s=0.0)

    def _cut_short(self) -> None:
        for future, _ in self._waiters:
            if not future.done():
                future.set_result(False)
        self._waiters.clear()

    def after_tick(self) -> None:
        """Called by the rig loop after each tick: answer the moves that have ended."""
        if self.world.arm is None or not self._waiters or not self.world.arm.controller.done:
            return
        for future, _ in self._waiters:
            if not future.done():
                future.set_result(True)
        self._waiters.clear()

    # --- streams -------------------------------------------------------------------------------
    def state(self, stamp: Stamp) -> ArmState:
        names, position, velocity, effort = self.world.arm.joint_state()
        return ArmState(stamp=stamp, arm=self.arm, tcp=self.tcp(),
                        joints=JointState(names=names, position=position.tolist(), velocity=velocity.tolist(),
                                          effort=effort.tolist()),
                        moving=not self.world.arm.controller.done)

    def tactile(self, stamp: Stamp, sensor: str) -> TactileFrame:
        press = self.world.tactile.frame()
        return TactileFrame(stamp=stamp, sensor=sensor, image=press.image, markers=press.markers_px)

    def wrench(self, stamp: Stamp, sensor: str) -> Wrench:
        force, torque = pad_wrench(self.world.model, self.world.data)
        _, _, _, effort = self.world.arm.joint_state()
        return Wrench(stamp=stamp, sensor=sensor, force=tuple(force.tolist()), torque=tuple(torque.tolist()),
                      joint_torques=effort.tolist())

    def audio(self, stamp: Stamp, mic: str, pcm: np.ndarray) -> AudioChunk:
        """One block of the mic's samples (mono); `stamp` is its first sample's time."""
        return AudioChunk(stamp=stamp, mic=mic, sample_rate=self.world.audio.SAMPLE_RATE, channels=1,
                          pcm=pcm.reshape(-1, 1).astype(np.float32))
