"""A real gateway process on the test bus, reached over HTTP and WebSocket like any client."""

from __future__ import annotations

from collections.abc import AsyncIterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest

from tests.conftest import Bus, free_port, wait_port


@dataclass
class Gateway:
    url: str
    ws_url: str
    client: httpx.AsyncClient


@pytest.fixture
async def gateway(bus: Bus, tmp_path: Path) -> AsyncIterator[Gateway]:
    port = free_port()
    bus.spawn("-m", "gateway", env={"TACTEX_GATEWAY_PORT": str(port),
                                    "TACTEX_GATEWAY_EXPECTED_SERVICES": "orchestrator"})
    wait_port(port, timeout=20)
    async with httpx.AsyncClient(base_url=f"http://127.0.0.1:{port}", timeout=10) as client:
        yield Gateway(f"http://127.0.0.1:{port}", f"ws://127.0.0.1:{port}", client)


def start_orchestrator(bus: Bus, tmp_path: Path):  # noqa: ANN201
    return bus.spawn("-m", "services.orchestrator",
                     env={"TACTEX_ORCHESTRATOR_STORE_PATH": str(tmp_path / "jobs.sqlite3")})
