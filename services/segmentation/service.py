"""The segmentation service: DETECT finds the requested objects in the camera's latest frame and returns
their masks with TactEx centroids (camera and robot-base frames).

Depth is the sensors service's per-pixel median over the last frames (DEPTH_FILTERED); colour is its
newest frame. Without extrinsics (camera not calibrated) detections carry `centroid_base = None`, so a
display still works and the pipeline skips what it cannot reach; calibrate with `tactex calibrate`.
"""

from __future__ import annotations

import asyncio
import logging
import time
from typing import Any

import numpy as np

from schemas.health import HealthState
from schemas.perception import Detections, DetectRequest
from schemas.rig import TruthMasksQuery
from schemas.sensors import DepthFilterRequest
from schemas.topics import CAMERA_RGBD, DEPTH_FILTERED, DETECT, DETECTIONS, RIG_TRUTH_MASKS
from services.core import BadRequest, Node, RequestTimeout
from services.core.waiting import wait_event
from services.segmentation.backends import NEEDS_TRUTH, BackendContext, TruthSource, make_backend
from services.segmentation.centroid import Pinhole
from services.segmentation.detector import detect
from services.segmentation.settings import SegmentationSettings

log = logging.getLogger(__name__)


class FrameWatch:
    """Notes when the camera last sent a frame, so a request can tell 'no camera' from 'slow camera'."""

    def __init__(self) -> None:
        self.last_seen: float | None = None
        self.arrived = asyncio.Event()

    async def follow(self, node: Node, camera: str) -> None:
        async for _ in node.subscribe(CAMERA_RGBD, camera=camera).arrivals():
            self.last_seen = time.monotonic()
            self.arrived.set()

    async def wait(self, within_s: float) -> bool:
        if self.last_seen is not None and time.monotonic() - self.last_seen <= within_s:
            return True
        self.arrived.clear()
        return await wait_event(self.arrived, within_s)

    def age_s(self) -> float | None:
        return None if self.last_seen is None else round(time.monotonic() - self.last_seen, 3)


def rig_truth(node: Node, loop: asyncio.AbstractEventLoop, camera: str) -> TruthSource:
    """The oracle's truth masks over the bus; called from the worker thread the backend runs in."""
    def fetch() -> tuple[np.ndarray, list[str]]:
        call = node.call(RIG_TRUTH_MASKS, TruthMasksQuery(camera=camera))
        reply = asyncio.run_coroutine_threadsafe(call, loop).result(RIG_TRUTH_MASKS.timeout_s + 2)
        return reply.instances, reply.kinds
    return fetch


async def main(node: Node, settings: SegmentationSettings | None = None) -> None:
    settings = settings or SegmentationSettings()
    loop = asyncio.get_running_loop()
    truth = rig_truth(node, loop, settings.camera) if settings.backend in NEEDS_TRUTH else None
    # Loaded once, synchronously: the service counts as alive (and DETECT is served) only after this.
    backend = make_backend(settings.backend, BackendContext(settings, truth))
    known = backend.labels
    frames = FrameWatch()
    busy = asyncio.Lock()  # one frame through the backend at a time
    latest = node.publisher(DETECTIONS, camera=settings.camera)

    async def find(request: DetectRequest) -> Detections:
        if request.camera != settings.camera:
            raise BadRequest(f"this segmentation service watches camera {settings.camera!r}, not {request.camera!r}")
        wanted = [label.strip().lower() for label in request.labels]
        unknown = sorted({label for label in wanted if label not in known})
        if unknown:
            raise BadRequest(f"unknown label(s) {', '.join(unknown)}; known: {', '.join(known)}",
                             details={"unknown": unknown, "known": known})
        if not await frames.wait(settings.frame_timeout_s):
            raise RequestTimeout(f"no frame from camera {settings.camera!r} within {settings.frame_timeout_s:g} s")
        frame = await node.call(DEPTH_FILTERED, DepthFilterRequest(camera=settings.camera,
                                                                   frames=settings.depth_frames),
                                camera=settings.camera)
        intr = frame.intrinsics
        extrinsics = np.array(frame.extrinsics.matrix) if frame.extrinsics is not None else None
        async with busy:
            found = await asyncio.to_thread(detect, backend, frame.rgb, frame.depth, wanted or known,
                                            Pinhole(intr.fx, intr.fy, intr.cx, intr.cy), extrinsics,
                                            settings.edge_band_px, settings.centroid_method)
        result = Detections(stamp=frame.stamp, camera=settings.camera, detections=found, model_id=backend.model_id)
        latest.put(result)
        return result

    def health() -> tuple[HealthState, dict[str, Any]]:
        details = {"backend": settings.backend, "model_id": backend.model_id, "camera_age_s": frames.age_s()}
        return ("ok" if frames.last_seen is not None else "degraded"), details

    node.serve(DETECT, find)
    node.set_health_check(health)
    log.info("segmentation up", extra={"backend": settings.backend, "model_id": backend.model_id})
    try:
        await frames.follow(node, settings.camera)
    finally:
        backend.close()
