"""`local_stack`: a platform started for a benchmark or an eval does not outlive the process that started it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT

pytestmark = [pytest.mark.slow, pytest.mark.skipif(sys.platform != "linux", reason="prctl(PR_SET_PDEATHSIG)")]

HOLDER = """
import asyncio, os, sys
from pathlib import Path
from services.core.stack import local_stack

async def main():
    async with local_stack(Path(sys.argv[1]), robot="stack-test", services=["llm"]):
        print("up", flush=True)
        await asyncio.sleep(600)

asyncio.run(main())
"""


def children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def alive(pid: int) -> bool:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return False
    return fields[0] != "Z"


def test_a_killed_holder_takes_its_platform_down(tmp_path: Path) -> None:
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(tmp_path / "stack")], cwd=ROOT, text=True,
                              stdout=subprocess.PIPE, env={**os.environ, "PYTHONPATH": str(ROOT)})
    launcher, services = None, []
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "up"
        (launcher,) = children(holder.pid)
        services = children(launcher)
        assert services, "the launcher runs the router and the service"
        holder.send_signal(signal.SIGKILL)  # no finally, no Ctrl-C: only the kernel can tell the launcher
        holder.wait()
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and any(alive(p) for p in [launcher, *services]):
            time.sleep(0.2)
        assert not any(alive(p) for p in [launcher, *services])
    finally:
        holder.kill()
        for pid in [*services, launcher]:  # a failed run must not leave them behind either
            if pid is not None and alive(pid):
                os.kill(pid, signal.SIGKILL)
