"""The `xarm` backend: a uFactory xArm / 850 through xarm-python-sdk's `XArmAPI` (blocking moves).

The SDK is imported when the backend starts, so the platform installs and runs without it. Every SDK
call blocks (the SDK waits on the controller), so each runs in a worker thread; the state poller is
its own thread too, so an e-stop never waits behind a move.
"""

from __future__ import annotations

import asyncio
import importlib
import math
import time

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.arm import ArmState, JointState
from schemas.base import Pose, Stamp
from services.arm import geometry
from services.arm.backends.base import ArmDriver
from services.arm.geometry import as_tuple, from_rpy, pose, to_rpy
from services.arm.settings import ArmSettings
from services.core import Conflict, ServiceUnavailable


class XArmConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ARM_XARM_", extra="ignore")

    accel_mmps2: float = Field(2000.0, gt=0, description="TCP acceleration (the SDK's default 2000 mm/s²)")
    joint_speed_deg_s: float = Field(30.0, gt=0, description="speed of the joint move home")


def _check(code: int, call: str) -> None:
    if code != 0:
        raise Conflict(f"xArm {call} returned code {code}", details={"code": code})


class XArmDriver(ArmDriver):
    def __init__(self, settings: ArmSettings, config: XArmConfig) -> None:
        super().__init__()
        self.settings, self.config = settings, config
        self.api = None
        self._poller: asyncio.Task | None = None
        self._names = [f"joint{i}" for i in range(1, 7)]

    async def start(self) -> None:
        try:
            wrapper = importlib.import_module("xarm.wrapper")
        except ImportError as exc:
            raise ServiceUnavailable("the xarm backend needs xarm-python-sdk (pip install xarm-python-sdk): "
                                     f"cannot import xarm.wrapper ({exc})") from exc
        ip = self.settings.xarm_ip
        if not ip:  # no default address: a wrong guess would drive somebody else's robot
            raise ServiceUnavailable("the xarm backend needs the controller's address: set TACTEX_ARM_XARM_IP")
        try:
            self.api = await asyncio.to_thread(wrapper.XArmAPI, ip, is_radian=False)
        except Exception as exc:  # the SDK raises plain exceptions when the socket cannot open
            raise ServiceUnavailable(f"no xArm controller answers at {ip}: {exc}") from exc
        if not getattr(self.api, "connected", False):
            raise ServiceUnavailable(f"no xArm controller answers at {ip} (TACTEX_ARM_XARM_IP)")
        await self.release()
        self._poller = asyncio.create_task(self._poll())
        await self.first_state(5.0, f"the xArm at {ip}")

    async def release(self) -> None:
        api = self.api
        await asyncio.to_thread(api.clean_error)
        await asyncio.to_thread(api.motion_enable, enable=True)
        await asyncio.to_thread(api.set_mode, 0)  # position mode
        await asyncio.to_thread(api.set_state, state=0)  # ready to move

    async def move(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                   accel_mps2: float | None = None) -> Pose:
        p = target.position
        q = geometry.tool_down(p.x, p.y) if tool_down else as_tuple(target.orientation)
        roll, pitch, yaw = (math.degrees(a) for a in to_rpy(q))
        code = await asyncio.to_thread(self.api.set_position, x=p.x * 1000, y=p.y * 1000, z=p.z * 1000, roll=roll,
                                       pitch=pitch, yaw=yaw, speed=speed_mps * 1000,
                                       mvacc=accel_mps2 * 1000 if accel_mps2 else self.config.accel_mmps2,
                                       wait=True)
        _check(code, "set_position")
        return (await self._read()).tcp

    async def home(self) -> Pose:
        code = await asyncio.to_thread(self.api.set_servo_angle, angle=list(self.settings.home_joints_rad),
                                       speed=math.radians(self.config.joint_speed_deg_s), is_radian=True, wait=True)
        _check(code, "set_servo_angle")
        return (await self._read()).tcp

    async def halt(self, emergency: bool) -> None:
        if emergency:
            await asyncio.to_thread(self.api.emergency_stop)
        else:
            await asyncio.to_thread(self.api.set_state, state=4)  # stop the motion, keep the motors on
            await asyncio.to_thread(self.api.set_state, state=0)

    async def close(self) -> None:
        if self._poller is not None:
            self._poller.cancel()
        if self.api is not None:
            await asyncio.to_thread(self.api.disconnect)

    async def _read(self) -> ArmState:
        state = await asyncio.to_thread(self._read_blocking)
        self._got_state(state)
        return state

    def _read_blocking(self) -> ArmState:
        code, tcp = self.api.get_position(is_radian=False)
        _check(code, "get_position")
        code, joints = self.api.get_servo_angle(is_radian=True)
        _check(code, "get_servo_angle")
        code, motion = self.api.get_state()
        x, y, z, roll, pitch, yaw = (float(v) for v in tcp[:6])
        q = from_rpy(math.radians(roll), math.radians(pitch), math.radians(yaw))
        return ArmState(stamp=Stamp(t=time.time(), frame_id="base"), arm=self.settings.arm,
                        joints=JointState(names=self._names, position=[float(a) for a in joints[:6]]),
                        tcp=pose(x / 1000, y / 1000, z / 1000, q), moving=code == 0 and motion == 1)

    async def _poll(self) -> None:
        while True:
            await self._read()
            await asyncio.sleep(self.settings.control_tick_s)  # state at the control tick
