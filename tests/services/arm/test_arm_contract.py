"""The arm service over real Zenoh against the rig in fast mode: moves, typed refusals, the queue,
Stop, the e-stop, and the probe on a soft and a hard reference cube through sensors + tactile."""

from __future__ import annotations

import asyncio
import math

import pytest

from schemas.arm import ArmCommandRequest, ArmResult, DeltaStep, EStop, Home, MoveTo, Probe, Stop
from schemas.base import Pose, Quaternion, Vector3
from schemas.rig import SceneLoad, TruthQuery
from schemas.topics import ARM_COMMAND, ARM_ESTOP, ARM_STATE, RIG_SCENE_LOAD, RIG_TRUTH_GET
from services.core import BadRequest, Cancelled, Conflict, Node, NotFound, RequestTimeout
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow
DOWN = Quaternion(w=0.0, x=1.0, y=0.0, z=0.0)  # tool z pointing down, as the arm holds it at home
RIG_ENV = {"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_CAMERA_HZ": "2", "TACTEX_RIG_TRUTH_HZ": "1"}
SCENE = """
name: arm_probe
seed: 3
objects:
  - {kind: cube, shore00: 20, length_mm: 30, x: -0.20, y: -0.40}
  - {kind: cube, shore00: 95, length_mm: 30, x: -0.05, y: -0.40}
"""


def at(x: float, y: float, z: float) -> Pose:
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=DOWN)


async def command(node: Node, cmd: object, timeout: float = 60.0) -> ArmResult:
    return await node.call(ARM_COMMAND, ArmCommandRequest(command=cmd, timeout_s=timeout), arm="main",
                           timeout=timeout + 1)


async def start(bus: Bus, node: Node, scene: str, arm_env: dict[str, str] | None = None, touch: bool = False) -> None:
    bus.spawn("-m", "sim_rig", env={**RIG_ENV, "TACTEX_RIG_SCENE": scene})
    if touch:
        none = {f"TACTEX_SENSORS_{k}_BACKEND": "none" for k in ("CAMERA", "AUDIO", "SCALE")}
        bus.spawn("-m", "services.sensors", env=none)
        bus.spawn("-m", "services.tactile")
    await wait_alive(node, "rig", timeout=30)
    states = node.subscribe(ARM_STATE, arm="main")
    bus.spawn("-m", "services.arm", env=arm_env)
    await wait_alive(node, "arm", timeout=30)
    if touch:  # the tactile service loads its hardness model before it counts as alive
        await wait_alive(node, "tactile", timeout=90)
    await asyncio.wait_for(states.recv(), 15)  # the backend is connected once the arm state flows
    node.release(states)


async def test_moves_refusals_queue_stop_and_estop(bus: Bus, node: Node) -> None:
    await start(bus, node, "reference_cubes", {"TACTEX_ARM_QUEUE_SIZE": "1"})
    states = node.subscribe(ARM_STATE, arm="main")

    moved = await command(node, MoveTo(pose=at(0.30, -0.10, 0.25), speed_mps=0.5))
    p = moved.final_state.tcp.position
    assert moved.ok and math.dist((p.x, p.y, p.z), (0.30, -0.10, 0.25)) < 0.002
    assert 0.1 < moved.duration_s < 3.0  # robot (simulated) time
    home = await command(node, Home())
    assert math.dist((home.final_state.tcp.position.x, home.final_state.tcp.position.z), (0.35, 0.30)) < 0.01

    step = await command(node, DeltaStep(dx_m=-0.01, dz_m=-0.01))  # a MULSA action, relative to the TCP
    moved_by = [b - a for a, b in zip(home.final_state.tcp.position.model_dump().values(),
                                      step.final_state.tcp.position.model_dump().values(), strict=True)]
    assert moved_by == pytest.approx([-0.01, 0.0, -0.01], abs=0.001)

    with pytest.raises(BadRequest, match="x_max"):
        await command(node, MoveTo(pose=at(0.90, 0.0, 0.2)))

    # A command that overruns its timeout is a typed timeout, and the arm does not go on alone.
    with pytest.raises(RequestTimeout, match="did not finish"):
        await command(node, MoveTo(pose=at(0.15, -0.35, 0.20), speed_mps=0.02), timeout=0.3)
    await asyncio.sleep(0.3)
    states.try_recv()
    assert not (await asyncio.wait_for(states.recv(), 5)).moving

    # Busy: one runs, one queues, the third is refused; Stop cancels the running and the queued one.
    slow = asyncio.ensure_future(command(node, MoveTo(pose=at(0.15, -0.35, 0.20), speed_mps=0.02)))
    await asyncio.sleep(0.3)
    queued = asyncio.ensure_future(command(node, Home()))
    await asyncio.sleep(0.1)
    with pytest.raises(Conflict, match="busy"):
        await command(node, Home())
    stopped = await command(node, Stop())
    assert stopped.kind == "stop"
    for task in (slow, queued):
        with pytest.raises(Cancelled):
            await task

    # E-stop during a move: it halts where it is, and nothing moves until it is released.
    target = at(0.15, -0.35, 0.20)
    moving = asyncio.ensure_future(command(node, MoveTo(pose=target, speed_mps=0.05)))
    await asyncio.sleep(0.5)
    node.put(ARM_ESTOP, EStop(reason="test"), arm="main")
    with pytest.raises(Cancelled, match="e-stop"):
        await asyncio.wait_for(moving, 1)
    with pytest.raises(Conflict, match="e-stop"):
        await command(node, Home())
    await asyncio.sleep(0.3)  # the arm catches up with its last command, then holds
    states.try_recv()
    first = await asyncio.wait_for(states.recv(), 5)
    await asyncio.sleep(0.5)
    later = await asyncio.wait_for(states.recv(), 5)
    a, b = first.tcp.position, later.tcp.position
    assert later.estopped and math.dist((a.x, a.y, a.z), (b.x, b.y, b.z)) < 0.001  # held still
    assert math.dist((b.x, b.y, b.z), (0.15, -0.35, 0.20)) > 0.02  # short of the target
    node.put(ARM_ESTOP, EStop(engaged=False), arm="main")
    await asyncio.sleep(0.3)
    assert (await command(node, Home())).ok


@pytest.mark.timeout(360)  # three simulated presses plus the tactile model's start: slow on a busy 2-core box
async def test_probe_soft_and_hard_cubes_and_no_contact(bus: Bus, node: Node) -> None:
    await start(bus, node, "reference_cubes", touch=True)
    await node.call(RIG_SCENE_LOAD, SceneLoad(text=SCENE))
    await asyncio.sleep(0.5)
    truth = await node.call(RIG_TRUTH_GET, TruthQuery())  # the test's privilege: where the cubes are
    for shore in (20, 95):  # the ends of the Shore 00 range the platform serves
        cube = next(o for o in truth.objects if abs(o.shore00 - shore) < 1e-6)
        c = cube.pose.position
        result = await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=c.z)))
        press = result.press
        assert press is not None and len(press.frames) == 8
        assert [f.depth_mm for f in press.frames] == pytest.approx([0.25 * i for i in range(8)])
        top = c.z + 0.015
        contact_z = press.contact_pose.position.z
        # the pad sinks into a soft object before the gel shows enough for the contact rule
        assert top - (0.010 if shore < 50 else 0.004) < contact_z < top + 0.001, (shore, contact_z, top)
        deepest = min(f.tcp.position.z for f in press.frames)
        assert contact_z - deepest < 0.006  # never past the gel's limit
        assert press.reference.frame.image.shape == (512, 512, 3)
        assert press.duration_s <= (20.0 if shore < 50 else 15.0), press.duration_s
        print(f"probe Shore 00 {shore}: {press.duration_s:.2f} s simulated, contact {1000 * (top - contact_z):.2f} mm "
              f"below the top")

    # Aimed at the top with a short search (as the orchestrator does), the same contact comes ~10 steps sooner.
    close = (await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=top), search_above_m=0.005))).press
    assert close.contact_pose.position.z == pytest.approx(contact_z, abs=0.0011)
    assert close.duration_s < press.duration_s - 1.5, (close.duration_s, press.duration_s)

    # A press that would pass the command's force limit is aborted, and the gel backs off to hover.
    with pytest.raises(Conflict, match="over the limit 1 N"):  # a Shore 95 press peaks at a few N
        await command(node, Probe(target=Vector3(x=c.x, y=c.y, z=c.z), max_force_n=1.0))
    states = node.subscribe(ARM_STATE, arm="main")
    assert (await asyncio.wait_for(states.recv(), 5)).tcp.position.z == pytest.approx(c.z + 0.08, abs=0.002)

    with pytest.raises(NotFound, match="no contact within travel"):
        await command(node, Probe(target=Vector3(x=-0.12, y=-0.45, z=0.15)))
