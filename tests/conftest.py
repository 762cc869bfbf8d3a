"""Shared fixtures: a real Zenoh router process, per-test robot namespaces, child processes."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; must precede the first mujoco import

import asyncio
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import AsyncIterator, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from services.core import CoreSettings, Node

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_port(port: int, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.05)
    raise TimeoutError(f"nothing listens on port {port} after {timeout} s")


@dataclass
class Bus:
    """A router endpoint plus a robot id unique to one test, so tests never see each other's keys."""

    endpoint: str
    robot: str
    procs: list[subprocess.Popen] = field(default_factory=list)

    @property
    def env(self) -> dict[str, str]:
        return {**os.environ, "TACTEX_ZENOH_CONNECT": self.endpoint, "TACTEX_ROBOT_ID": self.robot,
                "PYTHONUNBUFFERED": "1", "TACTEX_LOG_FORMAT": "text"}

    def settings(self, **overrides: object) -> CoreSettings:
        return CoreSettings(zenoh_connect=[self.endpoint], robot_id=self.robot, **overrides)

    def spawn(self, *args: str, env: dict[str, str] | None = None) -> subprocess.Popen:
        """Start `python ARGS...` (e.g. `-m services.orchestrator`) on this bus."""
        proc = subprocess.Popen([sys.executable, *args], cwd=ROOT, env={**self.env, **(env or {})},
                                stdin=subprocess.DEVNULL)
        self.procs.append(proc)
        return proc

    def stop_all(self) -> None:
        for proc in self.procs:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in self.procs:
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


@pytest.fixture(scope="session")
def router_endpoint() -> Iterator[str]:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    env = {**os.environ, "TACTEX_ROUTER_LISTEN": endpoint, "TACTEX_LOG_FORMAT": "text"}
    proc = subprocess.Popen([sys.executable, "-m", "services.core.router_main"], cwd=ROOT, env=env)
    wait_port(port)
    yield endpoint
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=5)


@pytest.fixture
def bus(router_endpoint: str) -> Iterator[Bus]:
    b = Bus(router_endpoint, f"t{uuid.uuid4().hex[:10]}")
    yield b
    b.stop_all()


@pytest.fixture
async def node(bus: Bus) -> AsyncIterator[Node]:
    n = Node("test", bus.settings())
    yield n
    n.close()


async def wait_alive(node: Node, service: str, timeout: float = 15.0) -> str:
    """Wait until an instance of `service` holds a liveliness token; returns its instance id."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = await node.alive(service, timeout=0.5)
        if found:
            return found[0][1]
        await asyncio.sleep(0.05)
    raise TimeoutError(f"{service} did not come up within {timeout} s")


async def wait_gone(node: Node, service: str, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not await node.alive(service, timeout=0.5):
            return
        await asyncio.sleep(0.05)
    raise TimeoutError(f"{service} still alive after {timeout} s")
