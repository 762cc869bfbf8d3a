"""The task rig over Zenoh: a packing episode behind the TactEx rig's device topics, in lockstep."""

from __future__ import annotations

import asyncio

import numpy as np
import pytest

from schemas.base import Pose, Vector3
from schemas.mulsa import TaskReset
from schemas.rig import RigArmMove, RigArmStop
from schemas.topics import (
    RIG_ARM_MOVE,
    RIG_ARM_STATE,
    RIG_ARM_STOP,
    RIG_AUDIO,
    RIG_CAMERA,
    RIG_CLOCK,
    RIG_SCALE,
    RIG_TACTILE,
    RIG_TASK_RESET,
    RIG_TASK_STATE,
    RIG_WRENCH,
)
from services.core import BadRequest, Node
from tests.conftest import Bus, wait_alive

pytestmark = pytest.mark.slow
ARM = "main"


@pytest.fixture
async def task_rig(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "sim_rig.tasks", env={"TACTEX_TASK_RIG_TASK": "packing", "TACTEX_TASK_RIG_IDLE_REPUBLISH_HZ": "20"})
    await wait_alive(node, "task_rig", timeout=60)


def _moved(pose: Pose, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0) -> Pose:
    p = pose.position
    return Pose(position=Vector3(x=p.x + dx, y=p.y + dy, z=p.z + dz), orientation=pose.orientation)


async def _recv(sub, timeout: float = 30.0):  # noqa: ANN001, ANN202 - any Subscriber, its message
    return await asyncio.wait_for(sub.recv(), timeout)


async def test_packing_episode_in_lockstep(task_rig: None, node: Node) -> None:
    info = await node.call(RIG_TASK_RESET, TaskReset(variant="back_flat", seed=1), timeout=60)
    assert (info.task, info.variant, info.num_actions, info.control_hz) == ("packing", "back_flat", 27, 10.0)
    streams = {  # capacity 1, latest wins: each holds the newest message of its stream
        "table": node.subscribe(RIG_CAMERA, camera="table", capacity=1),
        "wrist": node.subscribe(RIG_CAMERA, camera="wrist", capacity=1),
        "tactile": node.subscribe(RIG_TACTILE, sensor="gelsight", capacity=1),
        "gripper": node.subscribe(RIG_AUDIO, mic="gripper", capacity=1),
        "base": node.subscribe(RIG_AUDIO, mic="base", capacity=1),
        "scale": node.subscribe(RIG_SCALE, scale="table", capacity=1),
        "wrench": node.subscribe(RIG_WRENCH, sensor="wrist", capacity=1),
        "clock": node.subscribe(RIG_CLOCK, capacity=1),
        "task": node.subscribe(RIG_TASK_STATE, capacity=16),
    }
    arm = node.subscribe(RIG_ARM_STATE, arm=ARM, capacity=1)
    idle = [await _recv(arm, 5), await _recv(arm, 5)]  # re-sent while no move comes: no physics ran
    assert idle[0].stamp.t == idle[1].stamp.t and len(idle[0].joints.position) == 7
    assert idle[0].gripper_width_m == pytest.approx(0.04, abs=0.003)  # holding the 40 mm peg
    start = idle[-1].tcp

    tcp, t_prev = start, idle[-1].stamp.t
    for step in (1, 2, 3):
        result = await node.call(RIG_ARM_MOVE, RigArmMove(pose=_moved(tcp, dz=-0.001)), arm=ARM, timeout=30)
        assert result.completed and result.duration_s == pytest.approx(0.1)
        assert result.tcp.position.z == pytest.approx(tcp.position.z - 0.001, abs=3e-4)
        # absolute targets built on the measured TCP carry its tracking error along (see the README)
        assert result.tcp.position.x == pytest.approx(start.position.x, abs=1.5e-3)
        state = await _recv(streams["task"])
        while state.step < step:  # the reset's state may still be queued
            state = await _recv(streams["task"])
        assert (state.step, state.variant, state.done) == (step, "back_flat", False)
        assert {"bump_force_n", "peg_tilt_deg", "peg_above_floor_mm"} <= set(state.info)
        assert state.stamp.t == pytest.approx(t_prev + 0.1, abs=1e-6)
        tcp, t_prev = result.tcp, state.stamp.t

    msgs = {name: await _recv(sub) for name, sub in streams.items() if name != "task"}
    table, wrist = msgs["table"], msgs["wrist"]
    assert table.rgb.shape == (96, 128, 3) and wrist.rgb.shape == (96, 128, 3)
    assert table.depth.shape == (96, 128) and 0.1 < float(np.median(table.depth[table.depth > 0])) < 2.0
    assert table.intrinsics.width == 128 and table.intrinsics.fy > 0
    assert msgs["tactile"].image.shape == (96, 128, 3)
    for mic in ("gripper", "base"):
        chunk = msgs[mic]
        assert chunk.sample_rate == 44100 and chunk.pcm.shape == (4410, 1) and chunk.pcm.dtype == np.float32
        assert chunk.stamp.t == pytest.approx(t_prev - 0.1, abs=1e-6)  # the first sample of the period
    assert len(msgs["wrench"].joint_torques) == 7 and np.isfinite(msgs["wrench"].force).all()
    assert abs(msgs["scale"].grams) < 5.0  # tared at the start; the peg has not touched the base
    for name in ("table", "wrist", "tactile", "scale", "wrench", "clock"):
        assert msgs[name].stamp.t == pytest.approx(t_prev, abs=1e-6), name

    with pytest.raises(BadRequest, match="lockstep") as refused:
        await node.call(RIG_ARM_MOVE, RigArmMove(pose=_moved(tcp, dx=0.03)), arm=ARM, timeout=30)
    assert refused.value.details["reason"] == "StepTooLarge"
    with pytest.raises(BadRequest, match="joint"):
        await node.call(RIG_ARM_MOVE, RigArmMove(joints=[0.0] * 7), arm=ARM, timeout=30)
    stopped = await node.call(RIG_ARM_STOP, RigArmStop(), arm=ARM, timeout=30)
    assert not stopped.completed and stopped.tcp.position.z == pytest.approx(tcp.position.z, abs=1e-9)
    after = await _recv(arm, 5)  # neither the refusals nor the stop stepped the world
    assert after.stamp.t == pytest.approx(t_prev, abs=1e-6)
