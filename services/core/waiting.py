"""Waiting for an `asyncio.Event` with a timeout, without losing a cancellation.

Python 3.11's `asyncio.wait_for` returns the inner result when the outer task is cancelled in the same
loop iteration as the inner wait finishes (CPython gh-86296, fixed in 3.12): the cancel is swallowed and
the cancelled task runs on. A loop that waits on an event its sensors set many times a second hits that
window; the MULSA policy kept stepping the arm after it was stopped. `asyncio.timeout` has no such window.
"""

from __future__ import annotations

import asyncio


async def wait_event(event: asyncio.Event, timeout_s: float) -> bool:
    """Wait until EVENT is set or TIMEOUT_S pass; whether it was set. A cancellation always propagates."""
    try:
        async with asyncio.timeout(max(timeout_s, 0.0)):
            await event.wait()
    except TimeoutError:
        return event.is_set()
    return True
