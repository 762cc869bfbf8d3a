"""The closed loop's plumbing reproduces the demonstrations: the scripted expert's labels, recorded in
process, replayed as delta steps through the arm service (its setpoint, its pour axis) into the lockstep
task rig, give the same outcome. A policy that fails closed loop fails on its own account."""

from __future__ import annotations

import pytest

from schemas.arm import ArmCommandRequest, ArmResult
from schemas.mulsa import TaskReset
from schemas.topics import ARM_COMMAND, ARM_STATE, RIG_TASK_RESET
from services.core import Node
from services.mulsa import actions
from services.mulsa.evaluation import ARM_ENV, Harness
from services.mulsa.service import arm_step
from sim_rig.tasks import TASKS
from tests.conftest import Bus, wait_alive

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400)]


def expert_labels(task_name: str, variant: str, seed: int) -> tuple[list[int], dict[str, float], bool]:
    spec = TASKS[task_name]
    task = spec.make(variant, seed)
    expert = spec.expert(task)
    task.reset()
    labels: list[int] = []
    while True:
        labels.append(expert.act())
        result = task.step(labels[-1])
        if result.done:
            task.close()
            return labels, result.info, result.success


async def test_expert_packing_replayed_through_the_arm_service_seats_the_peg(bus: Bus, node: Node) -> None:
    labels, _, success = expert_labels("packing", "back_flat", 7)
    assert success
    bus.spawn("-m", "sim_rig.tasks", env={"TACTEX_TASK_RIG_TASK": "packing"})
    await wait_alive(node, "task_rig", timeout=60)
    states = node.subscribe(ARM_STATE, arm="main")
    bus.spawn("-m", "services.arm", env=ARM_ENV)
    await wait_alive(node, "arm", timeout=60)
    await states.recv()
    harness = Harness(node)  # its rig-state subscription
    await harness.settle()
    await node.call(RIG_TASK_RESET, TaskReset(variant="back_flat", seed=7))
    for label in labels:
        command = ArmCommandRequest(command=arm_step("packing", actions.delta("packing", label)))
        result: ArmResult = await node.call(ARM_COMMAND, command, arm="main")
        assert result.kind == "delta_step"
    final = None
    while (state := await harness.states.recv()) is not None:
        final = state
        if state.step == len(labels):
            break
    assert final is not None and final.success and final.done
