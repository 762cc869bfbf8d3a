"""WebSocket plumbing shared by the streaming routes."""

from __future__ import annotations

import asyncio
from collections.abc import Coroutine
from typing import Any

from fastapi import WebSocket
from starlette.websockets import WebSocketState


async def reject(websocket: WebSocket, code: str, message: str) -> None:
    """Answer a bad request on a socket with a typed error message, then close it (policy violation)."""
    if websocket.application_state is WebSocketState.CONNECTING:
        await websocket.accept()
    await websocket.send_json({"type": "error", "code": code, "message": message})
    await websocket.close(code=1008 if code in ("bad_request", "not_found") else 1011)


async def until_disconnect(websocket: WebSocket, work: Coroutine[Any, Any, None]) -> None:
    """Run `work` until it ends or the client goes away, whichever is first.

    Reading the socket is the only way to notice a client that left; without it a relay would hold
    its subscription until its next send.
    """

    async def watch() -> None:
        while (await websocket.receive())["type"] != "websocket.disconnect":
            pass  # clients send nothing the routes need

    tasks = [asyncio.create_task(work), asyncio.create_task(watch())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    finally:
        for task in tasks:
            task.cancel()
        results = await asyncio.gather(*tasks, return_exceptions=True)
    for result in results:  # surface a real failure of the work, not the cancellations
        if isinstance(result, Exception) and not isinstance(result, asyncio.CancelledError):
            raise result
