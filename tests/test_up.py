"""`tactex up` as a user runs it: everything comes up, a crash is restarted, Ctrl-C leaves no process."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx
import psutil
import pytest

from tests.conftest import ROOT, free_port

pytestmark = pytest.mark.slow


def wait_health(url: str, timeout: float, want: int = 200) -> dict:
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        try:
            last = httpx.get(url, timeout=2)
            if last.status_code == want:
                return last.json()
        except httpx.TransportError:
            pass
        time.sleep(0.2)
    raise TimeoutError(f"{url} not {want} after {timeout} s: {last.text if last else 'no answer'}")


TACTEX = Path(sys.executable).with_name("tactex")


def up_env(tmp_path: Path) -> tuple[dict[str, str], int]:
    port, gw = free_port(), free_port()
    env = {**os.environ, "TACTEX_UP_ROUTER": f"tcp/127.0.0.1:{port}", "TACTEX_GATEWAY_PORT": str(gw),
           "TACTEX_ORCHESTRATOR_STORE_PATH": str(tmp_path / "jobs.sqlite3"),
           "TACTEX_UP_LOG_DIR": str(tmp_path / "log"), "TACTEX_UP_BACKOFF_INITIAL_S": "0.2",
           "TACTEX_ROBOT_ID": "uptest"}
    return env, gw


def start_up(env: dict[str, str], tmp_path: Path) -> subprocess.Popen:
    # Output to a file, not a pipe: an undrained pipe would block the launcher once it fills.
    out = (tmp_path / "up.out").open("w")
    return subprocess.Popen([str(TACTEX), "up"], cwd=ROOT, env=env, stdout=out, stderr=subprocess.STDOUT)


def alive(processes: list[psutil.Process]) -> list[psutil.Process]:
    return [p for p in processes if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]


def test_up_starts_everything_restarts_crashes_and_stops_cleanly(tmp_path: Path) -> None:
    env, gw = up_env(tmp_path)
    up = start_up(env, tmp_path)
    try:
        health = wait_health(f"http://127.0.0.1:{gw}/health", timeout=60)
        assert {s["service"] for s in health["services"]} >= {"orchestrator", "gateway"}
        children = psutil.Process(up.pid).children(recursive=True)
        assert len(children) >= 3  # router, orchestrator, gateway

        status = subprocess.run([str(TACTEX), "status", "--json"], env={**env, "TACTEX_ZENOH_CONNECT":
                                env["TACTEX_UP_ROUTER"]}, capture_output=True, text=True, timeout=30)
        assert '"orchestrator"' in status.stdout and '"gateway"' in status.stdout

        orchestrator = next(p for p in children if "services.orchestrator" in " ".join(p.cmdline()))
        orchestrator.kill()
        wait_health(f"http://127.0.0.1:{gw}/health", timeout=10, want=503)
        restarted = wait_health(f"http://127.0.0.1:{gw}/health", timeout=30)
        running = [s for s in restarted["services"] if s["service"] == "orchestrator" and s["alive"]]
        assert len(running) == 1 and running[0]["health"]["pid"] != orchestrator.pid

        everyone = psutil.Process(up.pid).children(recursive=True)
        up.send_signal(signal.SIGINT)  # Ctrl-C
        up.wait(timeout=15)
        output = (tmp_path / "up.out").read_text()
        assert up.returncode == 0, output
        assert "TactEx platform up" in output and "TactEx platform stopped." in output
        time.sleep(0.2)
        survivors = alive(everyone)
        assert not survivors, f"orphans: {[p.cmdline() for p in survivors]}"
    finally:
        if up.poll() is None:
            up.kill()


def test_a_killed_launcher_takes_its_children_with_it(tmp_path: Path) -> None:
    env, gw = up_env(tmp_path)
    up = start_up(env, tmp_path)
    children: list[psutil.Process] = []
    try:
        wait_health(f"http://127.0.0.1:{gw}/health", timeout=60)
        children = psutil.Process(up.pid).children(recursive=True)
        up.kill()  # no chance to clean up: the kernel must end the children (PR_SET_PDEATHSIG)
        up.wait(timeout=5)
        deadline = time.monotonic() + 5
        while alive(children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not alive(children), f"orphans: {[p.cmdline() for p in alive(children)]}"
    finally:
        for p in alive(children):  # only the launcher's own: the test session has its router running
            p.kill()
