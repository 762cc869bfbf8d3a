"""Motion safety without a bus: the workspace box, the speed cap, the force limit aborting a move."""

from __future__ import annotations

import asyncio

import pytest

from schemas.arm import ArmState, DeltaStep, JointState, MoveTo
from schemas.base import Pose, Quaternion, Stamp, Vector3
from schemas.sensors import Wrench
from services.arm.backends.base import ArmDriver
from services.arm.motion import Motion
from services.arm.safety import ForceGuard, ForceLimitExceeded
from services.arm.settings import ArmSettings
from services.core import BadRequest


class SlowDriver(ArmDriver):
    """Moves take 10 s unless halted; records the speeds it was asked for."""

    def __init__(self) -> None:
        super().__init__()
        self.speeds: list[float] = []
        self.halted = 0
        self._got_state(ArmState(stamp=Stamp(t=1.0), arm="main", joints=JointState(names=[], position=[]),
                                 tcp=Pose(position=Vector3(x=0.3, y=0.0, z=0.3))))

    async def start(self) -> None: ...

    async def move(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                   accel_mps2: float | None = None) -> Pose:
        self.speeds.append(speed_mps)
        await asyncio.sleep(10)
        return target

    async def home(self) -> Pose:
        return self.latest.tcp

    async def halt(self, emergency: bool) -> None:
        self.halted += 1

    async def release(self) -> None: ...

    async def close(self) -> None: ...


class FakeWrenches:
    def __init__(self) -> None:
        self.queue: asyncio.Queue[Wrench] = asyncio.Queue()

    async def __aiter__(self):  # noqa: ANN204 - an async generator, as Subscriber's
        while True:
            yield await self.queue.get()


def wrench(fz: float) -> Wrench:
    return Wrench(stamp=Stamp(), sensor="wrist", force=(0.0, 0.0, fz), torque=(0.0, 0.0, 0.0))


async def test_force_over_the_limit_aborts_and_halts_the_move() -> None:
    wrenches = FakeWrenches()
    force = ForceGuard(wrenches)  # type: ignore[arg-type]
    reader = asyncio.create_task(force.run())
    driver = SlowDriver()
    motion = Motion(driver, ArmSettings(max_force_n=20.0), force)
    move = asyncio.create_task(motion.go(Pose(position=Vector3(x=0.0, y=-0.4, z=0.1)), 5.0))
    await asyncio.sleep(0.01)
    assert driver.speeds == [1.0]  # clipped to the arm's 1 m/s
    wrenches.queue.put_nowait(wrench(-12.0))
    await asyncio.sleep(0.01)
    assert not move.done()
    wrenches.queue.put_nowait(wrench(-25.0))
    with pytest.raises(ForceLimitExceeded, match="25.0 N over the limit 20 N"):
        await asyncio.wait_for(move, 1)
    assert driver.halted == 1
    force.tare()  # the probe zeroes the free gel's reading
    assert force.force_n() == 0.0
    reader.cancel()


async def test_targets_outside_the_box_and_oversized_deltas_are_refused() -> None:
    motion = Motion(SlowDriver(), ArmSettings(), ForceGuard(FakeWrenches()))  # type: ignore[arg-type]
    with pytest.raises(BadRequest, match="z_min"):
        await motion.move_to(MoveTo(pose=Pose(position=Vector3(x=0.0, y=-0.4, z=-0.01))))
    with pytest.raises(BadRequest, match="delta limit"):
        motion.delta_target(DeltaStep(dx_m=0.5))
    target = motion.delta_target(DeltaStep(dx_m=0.01, dz_m=-0.01))
    assert (target.position.x, target.position.z) == pytest.approx((0.31, 0.29))


class LaggingDriver(SlowDriver):
    """Reaches every target short by 0.4 mm in z, like an arm pressed against a contact."""

    async def move(self, target: Pose, speed_mps: float, *, tool_down: bool = False,
                   accel_mps2: float | None = None) -> Pose:
        p = target.position
        reached = Pose(position=Vector3(x=p.x, y=p.y, z=p.z + 0.0004), orientation=target.orientation)
        self._got_state(self.latest.model_copy(update={"tcp": reached}))
        return reached


async def test_delta_steps_add_up_on_the_setpoint_not_the_lagging_tcp() -> None:
    driver = LaggingDriver()
    motion = Motion(driver, ArmSettings(), ForceGuard(FakeWrenches()))  # type: ignore[arg-type]
    for _ in range(3):
        await motion.delta_step(DeltaStep(dz_m=-0.001))
    assert motion.setpoint is not None and motion.setpoint.position.z == pytest.approx(0.297)
    assert driver.latest.tcp.position.z == pytest.approx(0.2974)
    await motion.home()  # any other motion ends the stream: the next step starts from the measured TCP
    assert motion.delta_target(DeltaStep(dz_m=-0.001)).position.z == pytest.approx(0.2964)


async def test_a_setpoint_far_in_orientation_starts_a_new_delta_stream() -> None:
    driver = LaggingDriver()
    motion = Motion(driver, ArmSettings(), ForceGuard(FakeWrenches()))  # type: ignore[arg-type]
    await motion.delta_step(DeltaStep(drot_rad=0.05))
    assert motion.setpoint is not None
    # the arm was reset elsewhere: same place, 14° turned — the next step starts from the measured TCP
    turned = Pose(position=driver.latest.tcp.position, orientation=Quaternion(w=0.9925, x=0.0, y=0.0, z=0.1219))
    driver._got_state(driver.latest.model_copy(update={"tcp": turned}))
    target = motion.delta_target(DeltaStep(dz_m=-0.001))
    assert (target.orientation.w, target.orientation.z) == pytest.approx((0.9925, 0.1219), abs=1e-4)
