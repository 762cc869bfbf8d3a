"""Running a service: logging, a `Node`, signal handling, and a clean exit within 2 s."""

from __future__ import annotations

import asyncio
import logging
import os
import signal
import sys
from collections.abc import Awaitable, Callable, Coroutine
from typing import Any, TypeVar

import uvloop

from services.core.errors import ServiceError
from services.core.lifecycle import die_with_supervisor
from services.core.logging import configure_logging
from services.core.node import Node
from services.core.settings import CoreSettings

log = logging.getLogger(__name__)

ServiceMain = Callable[[Node], Awaitable[None]]
T = TypeVar("T")


def run_loop(main: Coroutine[Any, Any, T]) -> T:
    """Run a coroutine on the platform's event loop: uvloop, whose cross-thread wake-ups (every Zenoh
    sample and reply crosses one) cost less than asyncio's default loop."""
    return uvloop.run(main)
STOP_GRACE_S = 1.0


async def serve_until_stopped(service: str, main: ServiceMain, settings: CoreSettings) -> int:
    loop = asyncio.get_running_loop()
    stop = asyncio.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)
    node = Node(service, settings, announce=False)
    try:
        task = asyncio.create_task(main(node), name=f"{service}.main")
        # Let `main` run up to its first await, where it has declared its responders and subscribers;
        # only then does the service count as alive, so "alive" always means "answering".
        await asyncio.sleep(0)
        if not task.done():
            node.announce()
        stopper = asyncio.create_task(stop.wait())
        await asyncio.wait({task, stopper}, return_when=asyncio.FIRST_COMPLETED)
        stopper.cancel()
        if not task.done():
            log.info("stopping")
            task.cancel()
            await asyncio.wait({task}, timeout=STOP_GRACE_S)
            if not task.done():  # main swallowed the cancellation: do not let it hold the exit
                log.error("main did not stop within the grace period; exiting anyway")
                node.close()
                os._exit(1)
            return 0
        if task.cancelled():
            return 0
        if (exc := task.exception()) is not None:
            log.error("service main failed", exc_info=exc)
            return 1
        return 0
    finally:
        node.close()


def run(service: str, main: ServiceMain, settings: CoreSettings | None = None) -> None:
    """Entry point of a service process: `run("name", main)` in its `__main__`. Exits with a status."""
    die_with_supervisor()
    settings = settings or CoreSettings()
    configure_logging(service, settings.instance, settings.log_level, settings.log_format)
    try:
        code = run_loop(serve_until_stopped(service, main, settings))
    except ServiceError as exc:  # e.g. the router cannot be reached
        log.error(str(exc))
        code = 2
    sys.exit(code)
