"""The force watchdog over a real Zenoh session: too much force → e-stop, normal force → nothing."""

from __future__ import annotations

import asyncio

import pytest

from schemas.base import Stamp
from schemas.sensors import Wrench
from schemas.topics import ARM_ESTOP, WRENCH
from services.core import Node
from tests.conftest import Bus, wait_alive


async def test_excess_force_triggers_an_estop(bus: Bus, node: Node) -> None:
    estops = node.subscribe(ARM_ESTOP, arm="main")
    bus.spawn("-m", "services.safety", env={"TACTEX_SAFETY_MAX_FORCE_N": "20"})
    await wait_alive(node, "safety")
    wrench = node.publisher(WRENCH, sensor="wrist")
    wrench.put(Wrench(stamp=Stamp(), sensor="wrist", force=(3.0, 4.0, 5.0), torque=(0, 0, 0)))
    with pytest.raises(TimeoutError):
        await asyncio.wait_for(estops.recv(), 0.5)
    wrench.put(Wrench(stamp=Stamp(), sensor="wrist", force=(0.0, 12.0, 18.0), torque=(0, 0, 0)))
    estop = await asyncio.wait_for(estops.recv(), 5)
    assert estop.engaged and "21.6 N > 20 N" in estop.reason
    wrench.put(Wrench(stamp=Stamp(), sensor="wrist", force=(0.0, 12.0, 19.0), torque=(0, 0, 0)))
    with pytest.raises(TimeoutError):  # still over the limit: the same excursion, no second e-stop
        await asyncio.wait_for(estops.recv(), 0.5)


async def test_health_says_when_the_watchdog_is_blind(bus: Bus, node: Node) -> None:
    from schemas.health import HealthQuery
    from schemas.topics import HEALTH

    bus.spawn("-m", "services.safety", env={"TACTEX_SAFETY_STALE_AFTER_S": "0.3"})
    instance = await wait_alive(node, "safety")
    health = await node.call(HEALTH, HealthQuery(), service="safety", instance=instance)
    assert health.state == "degraded" and health.details["reason"] == "no wrench readings"
    wrench = node.publisher(WRENCH, sensor="wrist")
    wrench.put(Wrench(stamp=Stamp(), sensor="wrist", force=(1.0, 0.0, 0.0), torque=(0, 0, 0)))
    await asyncio.sleep(0.1)
    health = await node.call(HEALTH, HealthQuery(), service="safety", instance=instance)
    assert health.state == "ok"
