"""The policy service over real Zenoh, closed loop through the task rig, sensors and arm services:
start, one action per control tick, the step limit, stop, e-stop, and its typed refusals.

The policy is a tiny untrained one (the contract is about topics and replies, not skill): it is built
and saved here with the real checkpoint code, so the service loads it exactly as a trained one."""

from __future__ import annotations

import asyncio
import contextlib
import json
from pathlib import Path

import pytest

from schemas.arm import EStop
from schemas.mulsa import PolicyStart, PolicyStatus, PolicyStep, PolicyStop, TaskReset, TaskState
from schemas.sensors import DepthFilterRequest
from schemas.topics import (
    ARM_ESTOP,
    ARM_STATE,
    CAMERA_RGBD,
    DEPTH_FILTERED,
    MULSA_START,
    MULSA_STOP,
)
from services.core import BadRequest, Conflict, Node, ServiceUnavailable
from services.mulsa.evaluation import ARM_ENV, Harness
from tests.conftest import Bus, wait_alive
from tests.services.mulsa.helpers import tiny_policy

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400)]


async def status_where(statuses, predicate, timeout: float = 60.0) -> PolicyStatus:  # noqa: ANN001
    async def first() -> PolicyStatus:
        while True:
            status = await statuses.recv()
            if predicate(status):
                return status
    return await asyncio.wait_for(first(), timeout)


async def test_closed_loop_start_steps_stop_and_estop(bus: Bus, node: Node, tmp_path: Path) -> None:
    model_dir = tiny_policy(tmp_path / "policy")
    member_dir = tiny_policy(tmp_path / "member", seed=1)  # an ensemble member: its votes join every decision
    bus.spawn("-m", "sim_rig.tasks", env={"TACTEX_TASK_RIG_TASK": "packing"})
    await wait_alive(node, "task_rig", timeout=60)
    bus.spawn("-m", "services.sensors", env={"TACTEX_SENSORS_MIC": "base"})
    arm_states = node.subscribe(ARM_STATE, arm="main")
    bus.spawn("-m", "services.arm", env=ARM_ENV)
    bus.spawn("-m", "services.mulsa", env={"TACTEX_MULSA_MODEL_DIR": str(model_dir),
                                           "TACTEX_MULSA_ENSEMBLE_DIRS": json.dumps([str(member_dir)])})
    await wait_alive(node, "arm", timeout=60)
    await asyncio.wait_for(arm_states.recv(), 30)
    await wait_alive(node, "mulsa", timeout=90)
    harness = Harness(node)  # holds the subscriptions to steps, statuses and rig states
    steps, statuses, states = harness.steps, harness.statuses, harness.states
    await harness.settle()
    await harness.reset(TaskReset(variant="back_flat", seed=3))

    with pytest.raises(BadRequest, match="packing, not pouring"):
        await node.call(MULSA_START, PolicyStart(episode="wrong", task="pouring"))

    # the step limit: exactly 4 decisions, each followed by one rig control step
    started = await node.call(MULSA_START, PolicyStart(episode="four", task="packing", max_steps=4))
    assert started.state == "running" and started.model_id.startswith("mulsa-packing-cpu-")
    assert started.model_id.count("+") == 1  # primary + one member
    with pytest.raises(Conflict, match="running"):
        await node.call(MULSA_START, PolicyStart(episode="again", task="packing"))
    ended = await status_where(statuses, lambda s: s.episode == "four" and s.state != "running")
    assert (ended.state, ended.reason, ended.steps) == ("stopped", "timeout", 4)
    decisions: list[PolicyStep] = [await asyncio.wait_for(steps.recv(), 5) for _ in range(4)]
    assert [d.step for d in decisions] == [0, 1, 2, 3]
    assert all(0 <= d.label < 27 and len(d.delta) == 3 and abs(sum(d.probabilities) - 1) < 1e-4 for d in decisions)
    assert all(set(d.attention) == {"table", "audio", "tactile"} and abs(sum(d.attention.values()) - 1) < 1e-4
               for d in decisions)
    # one observation per tick: successive decisions are one control period (0.1 s sim) apart
    gaps = [b.stamp.t - a.stamp.t for a, b in zip(decisions, decisions[1:], strict=False)]
    assert gaps == pytest.approx([0.1] * 3, abs=1e-6)
    rig_steps: list[TaskState] = []
    while (state := states.try_recv()) is not None:
        rig_steps.append(state)
    assert [s.step for s in rig_steps][-4:] == [1, 2, 3, 4]

    # stop by request
    await node.call(MULSA_START, PolicyStart(episode="stopped", task="packing", max_steps=1000))
    await asyncio.wait_for(steps.recv(), 30)
    stopped = await node.call(MULSA_STOP, PolicyStop(reason="operator"))
    assert (stopped.state, stopped.reason) == ("stopped", "stopped")
    await asyncio.sleep(0.5)  # a move already sent when the stop came may still land
    harness.drain()
    await asyncio.sleep(1.5)  # 15 control periods: a policy that ran on would have stepped the rig
    assert states.try_recv() is None and steps.try_recv() is None

    # e-stop
    await node.call(MULSA_START, PolicyStart(episode="estop", task="packing", max_steps=1000))
    await asyncio.wait_for(steps.recv(), 30)
    node.publisher(ARM_ESTOP, arm="main").put(EStop(reason="test e-stop"))
    halted = await status_where(statuses, lambda s: s.episode == "estop" and s.state != "running")
    assert (halted.state, halted.reason, halted.message) == ("stopped", "estop", "test e-stop")


async def test_a_wrist_view_policy_gets_the_wrist_camera_through_the_sensors_service(bus: Bus, node: Node,
                                                                                   tmp_path: Path) -> None:
    """The table + wrist ablation (§7) reads a second camera: the sensors service streams it as an extra
    camera (`TACTEX_SENSORS_EXTRA_CAMERAS`), as `tactex eval mulsa` starts it for such a model."""
    model_dir = tiny_policy(tmp_path / "policy", "v_wrist")
    bus.spawn("-m", "sim_rig.tasks", env={"TACTEX_TASK_RIG_TASK": "packing"})
    await wait_alive(node, "task_rig", timeout=60)
    wrist_frames = node.subscribe(CAMERA_RGBD, camera="wrist")
    bus.spawn("-m", "services.sensors", env={"TACTEX_SENSORS_MIC": "base", "TACTEX_SENSORS_EXTRA_CAMERAS": "wrist"})
    bus.spawn("-m", "services.arm", env=ARM_ENV)
    bus.spawn("-m", "services.mulsa", env={"TACTEX_MULSA_MODEL_DIR": str(model_dir)})
    await wait_alive(node, "arm", timeout=60)
    await wait_alive(node, "mulsa", timeout=90)
    harness = Harness(node)
    await harness.settle()
    frame = None
    for _ in range(3):  # camera frames are best effort: a loaded machine may drop the one a reset sends
        await harness.reset(TaskReset(variant="left_flat", seed=1))
        with contextlib.suppress(TimeoutError):
            frame = await asyncio.wait_for(wrist_frames.recv(), 10)
            break
    assert frame is not None, "no wrist frame after 3 resets of the task rig"
    assert frame.camera == "wrist" and frame.rgb.ndim == 3 and frame.depth.shape == frame.rgb.shape[:2]

    await node.call(MULSA_START, PolicyStart(episode="wrist", task="packing", max_steps=3))
    ended = await status_where(harness.statuses, lambda s: s.episode == "wrist" and s.state != "running")
    assert (ended.state, ended.reason, ended.steps) == ("stopped", "timeout", 3)
    decisions = [await asyncio.wait_for(harness.steps.recv(), 5) for _ in range(3)]
    assert all(set(d.attention) == {"table", "wrist"} for d in decisions)
    with pytest.raises(ServiceUnavailable, match="no service answers"):  # streamed only: no depth queries
        await node.call(DEPTH_FILTERED, DepthFilterRequest(camera="wrist"), camera="wrist", timeout=0.5)


async def test_the_prior_correction_reaches_every_decision(bus: Bus, node: Node, tmp_path: Path) -> None:
    """With `TACTEX_MULSA_PRIOR_CORRECTION` the service adds w·log p(y) of the card's class counts to the
    logits: a prior that all but rules out every class but one decides each step, whatever the untrained
    logits say, and the published probabilities are the corrected ones."""
    model_dir = tiny_policy(tmp_path / "policy")
    card_path = model_dir / "card.json"
    card = json.loads(card_path.read_text())
    card["class_counts"] = [10**9 if label == 13 else 1 for label in range(27)]  # 13: stay on every axis
    card_path.write_text(json.dumps(card))
    bus.spawn("-m", "sim_rig.tasks", env={"TACTEX_TASK_RIG_TASK": "packing"})
    await wait_alive(node, "task_rig", timeout=60)
    bus.spawn("-m", "services.sensors", env={"TACTEX_SENSORS_MIC": "base"})
    bus.spawn("-m", "services.arm", env=ARM_ENV)
    bus.spawn("-m", "services.mulsa", env={"TACTEX_MULSA_MODEL_DIR": str(model_dir),
                                           "TACTEX_MULSA_PRIOR_CORRECTION": "1"})
    await wait_alive(node, "arm", timeout=60)
    await wait_alive(node, "mulsa", timeout=90)
    harness = Harness(node)
    await harness.settle()
    await harness.reset(TaskReset(variant="hard_slanted", seed=2))
    await node.call(MULSA_START, PolicyStart(episode="prior", task="packing", max_steps=3))
    ended = await status_where(harness.statuses, lambda s: s.episode == "prior" and s.state != "running")
    assert (ended.state, ended.steps) == ("stopped", 3)
    decisions = [await asyncio.wait_for(harness.steps.recv(), 5) for _ in range(3)]
    assert [d.label for d in decisions] == [13, 13, 13]
    assert all(d.probabilities[13] > 0.99 and d.delta == [0.0, 0.0, 0.0] for d in decisions)
