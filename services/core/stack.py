"""A whole platform in one folder: `tactex up` as a child process, for benchmarks and end-to-end tests.

It runs exactly what a user runs (router, rig, every service, gateway), with its own router port,
robot id, job store, logs and camera calibration under `workdir`, and hands back a client node on
that bus. Leaving the context stops it the way Ctrl-C does; on Linux the launcher also gets SIGTERM
when the process that started it dies without leaving the context (killed), so no platform outlives it.
"""

from __future__ import annotations

import asyncio
import ctypes
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from dataclasses import dataclass
from pathlib import Path

from services.core.node import Node
from services.core.settings import CoreSettings
from services.core.supervisor import OPT_IN_SERVICES, SERVICE_MODULES

TACTEX = Path(sys.executable).with_name("tactex")
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _terminate_with_parent() -> None:
    """Runs in the launcher's process before exec: SIGTERM it when its parent dies, however that happens
    (a `kill`ed eval or benchmark would otherwise leave a whole platform running, as it did)."""
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


@dataclass
class Stack:
    node: Node
    env: dict[str, str]
    workdir: Path
    gateway_url: str

    def log(self) -> str:
        path = self.workdir / "up.out"
        return path.read_text() if path.exists() else ""


def stack_env(workdir: Path, robot: str, services: list[str], rig_mode: str, extra: dict[str, str]) -> dict[str, str]:
    return {**os.environ, "TACTEX_UP_ROUTER": f"tcp/127.0.0.1:{free_port()}", "TACTEX_ROBOT_ID": robot,
            "TACTEX_GATEWAY_PORT": str(free_port()), "TACTEX_UP_SERVICES": ",".join(services),
            "TACTEX_UP_LOG_DIR": str(workdir / "log"), "TACTEX_RIG_MODE": rig_mode,
            "TACTEX_ORCHESTRATOR_STORE_PATH": str(workdir / "jobs.sqlite3"),
            "TACTEX_SENSORS_CALIBRATION_DIR": str(workdir / "calibration"), "MUJOCO_GL": "egl", **extra}


@asynccontextmanager
async def local_stack(workdir: Path, *, robot: str = "stack", services: list[str] | None = None,
                      rig_mode: str = "fast", env: dict[str, str] | None = None,
                      startup_timeout_s: float = 120.0) -> AsyncIterator[Stack]:
    """Start `tactex up` in `workdir`; yields once every service holds its liveliness token."""
    workdir.mkdir(parents=True, exist_ok=True)
    wanted = services or [s for s in SERVICE_MODULES if s not in OPT_IN_SERVICES]
    full_env = stack_env(workdir, robot, wanted, rig_mode, env or {})
    with (workdir / "up.out").open("w") as out:  # a file, not a pipe: an undrained pipe blocks the launcher
        up = subprocess.Popen([str(TACTEX), "up"], env=full_env, stdout=out, stderr=subprocess.STDOUT,
                              cwd=Path.cwd(), preexec_fn=_terminate_with_parent if sys.platform == "linux" else None)
    node: Node | None = None
    try:
        settings = CoreSettings(robot_id=robot, zenoh_connect=[full_env["TACTEX_UP_ROUTER"]], connect_timeout_s=30)
        node = await asyncio.to_thread(Node, "stack-client", settings, loop=asyncio.get_running_loop(),
                                       announce=False)
        await _wait_alive(node, up, wanted, startup_timeout_s, workdir)
        yield Stack(node, full_env, workdir, f"http://127.0.0.1:{full_env['TACTEX_GATEWAY_PORT']}")
    finally:
        if node is not None:
            node.close()
        if up.poll() is None:
            up.send_signal(signal.SIGINT)
            try:
                up.wait(timeout=20)
            except subprocess.TimeoutExpired:
                up.kill()
                up.wait()


async def _wait_alive(node: Node, up: subprocess.Popen, services: list[str], timeout_s: float, workdir: Path) -> None:
    deadline = time.monotonic() + timeout_s
    while True:
        alive = {service for service, _ in await node.alive(timeout=1.0)}
        missing = [s for s in services if s not in alive]
        if not missing:
            return
        if up.poll() is not None or time.monotonic() > deadline:
            tail = (workdir / "up.out").read_text()[-3000:]
            raise RuntimeError(f"the stack did not come up (missing: {', '.join(missing)}):\n{tail}")
        await asyncio.sleep(0.5)
