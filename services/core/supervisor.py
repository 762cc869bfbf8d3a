"""`tactex up`: the Zenoh router and each configured service as its own process, supervised.

Children run in their own process sessions (so Ctrl-C reaches only the supervisor, which then stops
services first and the router last) and ask the kernel for SIGKILL when the supervisor dies
(`lifecycle.die_with_supervisor`), so no orphan outlives it. A crashed service restarts with exponential backoff.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from services.core.lifecycle import SUPERVISOR_PID_ENV
from services.core.node import Node
from services.core.settings import DEFAULT_ROUTER, CoreSettings, EnvList
from services.core.waiting import wait_event, within

log = logging.getLogger(__name__)

# name → module run with `python -m`. New services register here.
SERVICE_MODULES: dict[str, str] = {
    "rig": "sim_rig",
    "sensors": "services.sensors",
    "tactile": "services.tactile",
    "arm": "services.arm",
    "llm": "services.llm",
    "segmentation": "services.segmentation",
    "orchestrator": "services.orchestrator",
    "safety": "services.safety",
    "gateway": "gateway",
    "task_rig": "sim_rig.tasks",
    "mulsa": "services.mulsa",
}
# Started only when named in TACTEX_UP_SERVICES: the MULSA task rig answers the same rig.arm.move as
# `rig`, so a stack runs one or the other (MULSA: task_rig,sensors,arm,mulsa); mulsa loads one task's policy.
OPT_IN_SERVICES = frozenset({"task_rig", "mulsa"})
ROUTER_MODULE = "services.core.router_main"
STABLE_AFTER_S = 30.0  # a child that ran this long starts its backoff afresh


class UpSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_UP_", extra="ignore")

    services: EnvList = Field(default_factory=lambda: [s for s in SERVICE_MODULES if s not in OPT_IN_SERVICES],
                              description="default: all but the opt-in ones, in order")
    router: str = Field(DEFAULT_ROUTER, description="endpoint the router listens on and services connect to")
    startup_timeout_s: float = Field(60.0, gt=0)
    backoff_initial_s: float = Field(0.5, gt=0)
    backoff_max_s: float = Field(15.0, gt=0)
    stop_timeout_s: float = Field(3.0, gt=0, description="SIGTERM, then SIGKILL after this long")
    log_dir: Path = Path("var/log")

    @field_validator("services")
    @classmethod
    def _known(cls, value: list[str]) -> list[str]:
        unknown = [s for s in value if s not in SERVICE_MODULES]
        if unknown:
            raise ValueError(f"unknown service(s) {unknown}; known: {sorted(SERVICE_MODULES)}")
        return value


def _write_line(logfile: Any, raw: bytes, text: str) -> None:
    logfile.write(raw)
    logfile.flush()
    sys.stdout.write(text)
    sys.stdout.flush()


@dataclass
class Child:
    name: str
    module: str
    env: dict[str, str]
    log_path: Path
    process: asyncio.subprocess.Process | None = None
    started_at: float = 0.0
    restarts: int = 0
    crashes_in_row: int = 0
    restart_at: float | None = None
    pump: asyncio.Task | None = field(default=None, repr=False)

    async def start(self) -> None:
        self.process = await asyncio.create_subprocess_exec(
            sys.executable, "-m", self.module, env=self.env, stdin=asyncio.subprocess.DEVNULL,
            stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.STDOUT, start_new_session=True,
        )
        self.started_at = time.monotonic()
        self.pump = asyncio.create_task(self._forward_output(self.process))

    async def _forward_output(self, process: asyncio.subprocess.Process) -> None:
        """Prefix each line with the service name on our stdout and keep a log file per service."""
        assert process.stdout is not None
        with self.log_path.open("ab") as logfile:
            async for line in process.stdout:
                text = f"{self.name:>13} | {line.decode(errors='replace')}"
                # Off the loop: a terminal or pipe that stops reading must not stall supervision.
                await asyncio.to_thread(_write_line, logfile, line, text)

    @property
    def running(self) -> bool:
        return self.process is not None and self.process.returncode is None

    async def stop(self, timeout: float) -> None:
        if self.process is None or self.process.returncode is not None:
            return
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.process.pid, signal.SIGTERM)
        try:
            await within(self.process.wait(), timeout)
        except TimeoutError:
            log.warning("did not stop in time, killing", extra={"child": self.name})
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, signal.SIGKILL)
            await self.process.wait()
        if self.pump:
            await asyncio.gather(self.pump, return_exceptions=True)


class Supervisor:
    def __init__(self, settings: UpSettings, core: CoreSettings) -> None:
        self.settings, self.core = settings, core
        settings.log_dir.mkdir(parents=True, exist_ok=True)
        base_env = {**os.environ, "TACTEX_ROBOT_ID": core.robot_id, "TACTEX_ZENOH_CONNECT": settings.router,
                    "TACTEX_ROUTER_LISTEN": settings.router, "PYTHONUNBUFFERED": "1",
                    SUPERVISOR_PID_ENV: str(os.getpid())}
        others = ",".join(s for s in settings.services if s != "gateway")
        self.router = Child("router", ROUTER_MODULE, base_env, settings.log_dir / "router.log")
        self.children = [
            Child(name, SERVICE_MODULES[name],
                  {**base_env, "TACTEX_GATEWAY_EXPECTED_SERVICES": others} if name == "gateway" else base_env,
                  settings.log_dir / f"{name}.log")
            for name in settings.services
        ]
        self.stopping = asyncio.Event()

    async def run(self) -> int:
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, self.stopping.set)
        try:
            await self.router.start()
            node = Node("launcher", self.core.model_copy(update={"zenoh_connect": [self.settings.router]}),
                        announce=False)
            try:
                for child in self.children:
                    await child.start()
                if not await self._wait_healthy(node):
                    return 1
                self._print_ready()
                await self._supervise()
                return 0
            finally:
                node.close()
        finally:
            await self._stop_all()

    async def _wait_healthy(self, node: Node) -> bool:
        deadline = time.monotonic() + self.settings.startup_timeout_s
        wanted = set(self.settings.services)
        while not self.stopping.is_set():
            alive = {service for service, _ in await node.alive(timeout=0.5)}
            if wanted <= alive:
                return True
            if time.monotonic() > deadline:
                log.error("services did not come up", extra={"missing": sorted(wanted - alive)})
                return False
            await self._restart_crashed()
            await asyncio.sleep(0.2)
        return False

    def _print_ready(self) -> None:
        lines = ["", f"TactEx platform up — robot {self.core.robot_id}, router {self.settings.router}"]
        for child in [self.router, *self.children]:
            pid = child.process.pid if child.process else "-"
            lines.append(f"  {child.name:<14} pid {pid:<8} log {child.log_path}")
        if "gateway" in self.settings.services:
            url = self._gateway_url()
            lines += [f"  console  {url}/console/", f"  API docs {url}/docs", f"  health   {url}/health"]
        lines.append("Ctrl-C stops everything.\n")
        print("\n".join(lines), flush=True)

    def _gateway_url(self) -> str:
        from gateway.settings import GatewaySettings  # the gateway's own settings decide its address

        gateway = GatewaySettings()
        return f"http://{gateway.host}:{gateway.port}"

    async def _supervise(self) -> None:
        while not self.stopping.is_set():
            await self._restart_crashed()
            await wait_event(self.stopping, 0.2)

    async def _restart_crashed(self) -> None:
        for child in [self.router, *self.children]:
            if child.running or self.stopping.is_set():
                continue
            now = time.monotonic()
            if child.restart_at is None:  # just noticed the exit: schedule the restart
                if now - child.started_at > STABLE_AFTER_S:
                    child.crashes_in_row = 0
                delay = min(self.settings.backoff_initial_s * 2**child.crashes_in_row, self.settings.backoff_max_s)
                child.restart_at = now + delay
                code = child.process.returncode if child.process else None
                log.warning("service exited; restarting", extra={"child": child.name, "code": code,
                                                                  "in_s": round(delay, 2)})
            elif now >= child.restart_at:
                child.crashes_in_row += 1
                child.restarts += 1
                child.restart_at = None
                await child.start()

    async def _stop_all(self) -> None:
        self.stopping.set()
        await asyncio.gather(*(c.stop(self.settings.stop_timeout_s) for c in self.children))
        await self.router.stop(self.settings.stop_timeout_s)
        print("TactEx platform stopped.", flush=True)
