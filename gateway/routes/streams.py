"""`GET /streams` and `WS /ws/streams/{stream}`: live sensor streams relayed from the bus.

`/ws/streams/camera.rgbd?camera=table&max_hz=10` sends the table camera's colour image as JPEG binary
messages at most 10 times a second; a stream without images (e.g. `scale.reading`) sends JSON text.
The relay reads a latest-wins queue of one: a slow client only ever gets fewer, newer frames, and the
bus never waits for it.
"""

from __future__ import annotations

import asyncio
import math
import time

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from gateway.deps import WsNodeDep, WsSettingsDep
from gateway.streams import UnknownStream, image_field, resolve, streamable_topics, to_jpeg
from gateway.ws import reject, until_disconnect

router = APIRouter(tags=["streams"])

RESERVED = {"max_hz", "quality"}


@router.get("/streams")
async def list_streams() -> dict[str, dict[str, object]]:
    return {name: {"key": t.template, "params": t.params, "model": t.model.__name__, "doc": t.doc}
            for name, t in streamable_topics().items()}


@router.websocket("/ws/streams/{stream}")
async def stream(websocket: WebSocket, stream: str, node: WsNodeDep, settings: WsSettingsDep) -> None:
    query = dict(websocket.query_params)
    try:
        max_hz = min(float(query.get("max_hz", settings.stream_max_hz)), settings.stream_max_hz)
        quality = int(query.get("quality", settings.jpeg_quality))
        if not math.isfinite(max_hz) or max_hz <= 0 or not 10 <= quality <= 100:
            raise ValueError("max_hz must be a number > 0 and quality within 10..100")
        topic, params = resolve(stream, {k: v for k, v in query.items() if k not in RESERVED})
        sub = node.subscribe(topic, capacity=1, **params)  # checks every value is one key chunk
    except (UnknownStream, ValueError) as exc:
        await reject(websocket, "bad_request", str(exc))
        return
    await websocket.accept()
    period = 1.0 / max_hz

    async def relay() -> None:
        last = 0.0
        async for message in sub:
            wait = last + period - time.monotonic()
            if wait > 0:
                await asyncio.sleep(wait)
                message = sub.try_recv() or message  # a newer one if it came meanwhile, else this one
            last = time.monotonic()
            image = image_field(message)
            if image is not None:
                await websocket.send_bytes(await asyncio.to_thread(to_jpeg, image, quality))
            else:
                await websocket.send_text(message.model_dump_json())

    try:
        await until_disconnect(websocket, relay())
    except WebSocketDisconnect:
        pass
    finally:
        node.release(sub)
