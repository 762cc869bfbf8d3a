"""A service process stops cleanly and quickly on SIGINT and SIGTERM."""

from __future__ import annotations

import asyncio
import signal
import time

import pytest

from services.core import Node
from tests.conftest import Bus, wait_alive, wait_gone


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
async def test_service_exits_within_two_seconds(bus: Bus, node: Node, sig: signal.Signals) -> None:
    proc = bus.spawn("-m", "tests.helpers.bus_peer", "responder")
    await wait_alive(node, "peer-responder")
    started = time.monotonic()
    proc.send_signal(sig)
    while proc.poll() is None and time.monotonic() - started < 5:
        await asyncio.sleep(0.02)
    elapsed = time.monotonic() - started
    assert proc.returncode == 0, f"exit code {proc.returncode}"
    assert elapsed < 2.0, f"took {elapsed:.2f} s to stop"
    await wait_gone(node, "peer-responder", timeout=2)


async def test_health_query_answers_per_instance(bus: Bus, node: Node) -> None:
    from schemas.health import HealthQuery, ServiceHealth
    from schemas.topics import HEALTH

    bus.spawn("-m", "tests.helpers.bus_peer", "idle")
    instance = await wait_alive(node, "peer-idle")
    health = await node.call(HEALTH, HealthQuery(), service="peer-idle", instance=instance)
    assert isinstance(health, ServiceHealth)
    assert health.service == "peer-idle" and health.state == "ok" and health.uptime_s >= 0


async def test_unreachable_router_fails_clearly() -> None:
    from services.core import CoreSettings, ServiceUnavailable
    from tests.conftest import free_port

    settings = CoreSettings(zenoh_connect=[f"tcp/127.0.0.1:{free_port()}"], connect_timeout_s=0.3)
    with pytest.raises(ServiceUnavailable, match="cannot reach the Zenoh router"):
        Node("x", settings)
