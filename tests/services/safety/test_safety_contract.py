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
