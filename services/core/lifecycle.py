"""Process lifecycle helpers shared by every entry point."""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal

SUPERVISOR_PID_ENV = "TACTEX_SUPERVISOR_PID"  # set by `tactex up` for the processes it starts
_PR_SET_PDEATHSIG = 1


def die_with_supervisor() -> None:
    """Under `tactex up`: have the kernel SIGKILL this process when the supervisor dies (Linux), so no
    service outlives a killed launcher. Called first thing in each process, not in a fork hook."""
    supervisor = os.environ.get(SUPERVISOR_PID_ENV)
    if not supervisor:
        return
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != int(supervisor):  # it died before we armed the signal
        os._exit(1)
