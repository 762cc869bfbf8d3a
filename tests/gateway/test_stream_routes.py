"""`WS /ws/streams/{stream}`: JPEG frames at the client's rate, JSON for data, and no back-pressure."""

from __future__ import annotations

import asyncio
import json
import time

import cv2
import numpy as np
import pytest
from websockets.asyncio.client import connect

from schemas.topics import CAMERA_RGBD
from services.core import Node
from tests.conftest import Bus, wait_alive
from tests.gateway.conftest import Gateway

pytestmark = pytest.mark.slow


async def test_camera_stream_sends_jpeg_at_the_requested_rate(bus: Bus, node: Node, gateway: Gateway) -> None:
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-rgbd", "30")
    await wait_alive(node, "peer-publish-rgbd")
    async with connect(f"{gateway.ws_url}/ws/streams/camera.rgbd?camera=table&max_hz=5") as ws:
        first = await asyncio.wait_for(ws.recv(), 10)
        started, count = time.monotonic(), 0
        while time.monotonic() - started < 2.0:
            await asyncio.wait_for(ws.recv(), 5)
            count += 1
    image = cv2.imdecode(np.frombuffer(first, np.uint8), cv2.IMREAD_COLOR)
    assert isinstance(first, bytes) and image.shape == (240, 320, 3)
    assert image[..., 2].mean() > 150 and image[..., 0].mean() < 50  # red survives (OpenCV is BGR)
    assert 5 <= count <= 12, count


async def test_data_stream_sends_json(bus: Bus, node: Node, gateway: Gateway) -> None:
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-scale", "100000", "50")
    async with connect(f"{gateway.ws_url}/ws/streams/scale.reading?scale=table") as ws:
        reading = json.loads(await asyncio.wait_for(ws.recv(), 10))
    assert reading["scale"] == "table" and "grams" in reading


@pytest.mark.parametrize("path", ["/ws/streams/nope", "/ws/streams/camera.rgbd?lens=wide",
                                  "/ws/streams/camera.rgbd?max_hz=-1", "/ws/streams/camera.rgbd?max_hz=nan",
                                  "/ws/streams/camera.rgbd?camera=*", "/ws/streams/camera.rgbd?camera=a%20b",
                                  "/ws/streams/camera.rgbd?camera=", "/ws/streams/rig.truth"])
async def test_bad_stream_requests_get_a_typed_error(gateway: Gateway, path: str) -> None:
    async with connect(gateway.ws_url + path) as ws:
        message = json.loads(await ws.recv())
    assert message["type"] == "error" and message["code"] == "bad_request"


async def test_a_stalled_client_slows_neither_the_bus_nor_other_clients(
        bus: Bus, node: Node, gateway: Gateway) -> None:
    frames = node.subscribe(CAMERA_RGBD, camera="table", capacity=1)
    bus.spawn("-m", "tests.helpers.bus_peer", "publish-rgbd", "30")
    await wait_alive(node, "peer-publish-rgbd")
    url = f"{gateway.ws_url}/ws/streams/camera.rgbd?camera=table&max_hz=30"
    async with connect(url, max_queue=1) as _stalled, connect(url) as fast:
        await asyncio.sleep(1.0)  # the stalled socket's buffers fill with ~100 kB frames meanwhile
        started, received = time.monotonic(), 0
        while time.monotonic() - started < 2.0:
            await asyncio.wait_for(fast.recv(), 5)
            received += 1
        seqs = []
        started = time.monotonic()
        while time.monotonic() - started < 1.0:
            seqs.append((await asyncio.wait_for(frames.recv(), 5)).stamp.seq)
        health_started = time.monotonic()
        health = await gateway.client.get("/services")
        health_s = time.monotonic() - health_started
    assert received >= 30, f"the other client got only {received} frames in 2 s at 30 Hz"
    assert seqs[-1] - seqs[0] >= 20, "the publisher slowed down"
    assert health.status_code == 200 and health_s < 1.0
