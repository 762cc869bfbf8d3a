"""`/health` and `/services` follow liveliness: a killed service is reported."""

from __future__ import annotations

import asyncio
from pathlib import Path

import pytest

from services.core import Node
from tests.conftest import Bus, wait_alive
from tests.gateway.conftest import Gateway, start_orchestrator

pytestmark = pytest.mark.slow


async def poll_health(gateway: Gateway, status: int, timeout: float = 10.0) -> dict:
    deadline = asyncio.get_running_loop().time() + timeout
    while True:
        response = await gateway.client.get("/health")
        if response.status_code == status or asyncio.get_running_loop().time() > deadline:
            assert response.status_code == status, response.text
            return response.json()
        await asyncio.sleep(0.1)


async def test_health_reports_a_killed_service(bus: Bus, node: Node, gateway: Gateway, tmp_path: Path) -> None:
    degraded = await poll_health(gateway, 503)
    assert degraded["missing"] == ["orchestrator"]

    orchestrator = start_orchestrator(bus, tmp_path)
    await wait_alive(node, "orchestrator")
    healthy = await poll_health(gateway, 200)
    assert healthy["status"] == "ok"
    by_service = {s["service"]: s for s in healthy["services"]}
    assert by_service["orchestrator"]["alive"] and by_service["orchestrator"]["health"]["state"] == "ok"
    assert by_service["gateway"]["alive"]

    orchestrator.kill()
    lost = await poll_health(gateway, 503)
    assert lost["missing"] == ["orchestrator"]
    entry = next(s for s in lost["services"] if s["service"] == "orchestrator")
    assert entry["alive"] is False

    services = (await gateway.client.get("/services")).json()
    assert {(s["service"], s["alive"]) for s in services} >= {("gateway", True), ("orchestrator", False)}


async def test_openapi_and_console_are_served(gateway: Gateway) -> None:
    assert (await gateway.client.get("/docs")).status_code == 200
    spec = (await gateway.client.get("/openapi.json")).json()
    assert {"/analyze", "/health", "/jobs/{job_id}"} <= set(spec["paths"])
    console = await gateway.client.get("/", follow_redirects=True)
    assert console.status_code == 200 and "TactEx console" in console.text
