"""`/health` and `/services` follow liveliness: a killed service is reported."""

from __future__ import annotations

import asyncio
from pathlib import Path

import pytest

from services.core import Node
from tests.conftest import Bus, wait_alive
from tests.gateway.conftest import Gateway, start_orchestrator

pytestmark = pytest.mark.slow


async def poll_health(gateway: Gateway, status: int, missing: list[str] | None = None,
                      timeout: float = 15.0) -> dict:
    """Poll /health until it answers `status` (and, if given, exactly these missing services)."""
    deadline = asyncio.get_running_loop().time() + timeout
    while True:
        response = await gateway.client.get("/health")
        body = response.json()
        if response.status_code == status and (missing is None or body["missing"] == missing):
            return body
        assert asyncio.get_running_loop().time() < deadline, response.text
        await asyncio.sleep(0.1)


async def test_health_reports_a_killed_service(bus: Bus, node: Node, gateway: Gateway, tmp_path: Path) -> None:
    await poll_health(gateway, 503, missing=["orchestrator"])

    orchestrator = start_orchestrator(bus, tmp_path)
    await wait_alive(node, "orchestrator")
    healthy = await poll_health(gateway, 200)
    assert healthy["status"] == "ok"
    by_service = {s["service"]: s for s in healthy["services"]}
    assert by_service["orchestrator"]["alive"] and by_service["orchestrator"]["health"]["state"] == "ok"
    assert by_service["gateway"]["alive"]

    orchestrator.kill()
    lost = await poll_health(gateway, 503, missing=["orchestrator"])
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
