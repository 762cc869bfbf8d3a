import asyncio

import pytest

from services.core.waiting import wait_event


async def _wait_forever(event: asyncio.Event, wait) -> None:  # noqa: ANN001 - the wait under test
    while True:
        await wait(event)
        event.clear()


async def _cancel_as_event_fires(wait) -> asyncio.Task:  # noqa: ANN001
    """Cancel the waiting task in the same loop iteration as its event is set (what a stop that comes while
    sensor messages stream does)."""
    event = asyncio.Event()
    task = asyncio.create_task(_wait_forever(event, wait))
    await asyncio.sleep(0.01)
    event.set()
    task.cancel()
    await asyncio.sleep(0.05)
    return task


async def test_a_cancel_that_comes_as_the_event_fires_stops_the_waiter() -> None:
    task = await _cancel_as_event_fires(lambda e: wait_event(e, 5.0))
    assert task.cancelled()


async def test_python_3_11_wait_for_loses_that_cancel() -> None:
    """Why wait_event exists: on 3.11 the same pattern with asyncio.wait_for keeps running."""
    import sys

    if sys.version_info >= (3, 12):
        pytest.skip("fixed in CPython 3.12 (gh-86296)")
    task = await _cancel_as_event_fires(lambda e: asyncio.wait_for(e.wait(), 5.0))
    try:
        assert not task.done()
    finally:
        task.cancel()
        await asyncio.gather(task, return_exceptions=True)


async def test_returns_whether_the_event_was_set() -> None:
    event = asyncio.Event()
    assert await wait_event(event, 0.01) is False
    event.set()
    assert await wait_event(event, 0.01) is True
