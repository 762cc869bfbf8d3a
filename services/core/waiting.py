"""Waiting with a timeout, without losing a cancellation: use these instead of `asyncio.wait_for`.

Python 3.11's `asyncio.wait_for` returns the inner result when the outer task is cancelled in the same
loop iteration as the inner wait finishes (CPython gh-86296, fixed in 3.12): the cancel is swallowed and
the cancelled task runs on. A loop that waits on an event its sensors set many times a second hits that
window; the MULSA policy kept stepping the arm after it was stopped. `asyncio.timeout` has no such window.
"""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable
from typing import TypeVar

T = TypeVar("T")


async def within(awaitable: Awaitable[T], timeout_s: float | None) -> T:
    """`await awaitable`, or TimeoutError after TIMEOUT_S (None: no limit), as `asyncio.wait_for` on 3.12."""
    async with asyncio.timeout(timeout_s):
        return await awaitable


async def wait_event(event: asyncio.Event, timeout_s: float) -> bool:
    """Wait until EVENT is set or TIMEOUT_S pass; whether it was set. A cancellation always propagates."""
    try:
        await within(event.wait(), max(timeout_s, 0.0))
    except TimeoutError:
        return event.is_set()
    return True
