"""The sensors service: one driver per device kind → canonical topics; filtered depth, audio windows and
camera extrinsics on request; per-device frame counts and ages in health."""

from __future__ import annotations

import asyncio
import logging
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel

from schemas.base import Stamp, Transform
from schemas.health import HealthState
from schemas.sensors import AudioChunk, AudioWindowRequest, DepthFilterRequest, ExtrinsicsUpdate, RgbdFrame
from schemas.topics import (
    AUDIO_CHUNK,
    AUDIO_WINDOW,
    CAMERA_RGBD,
    DEPTH_FILTERED,
    SCALE_READING,
    SET_EXTRINSICS,
    TACTILE_FRAME,
    WRENCH,
    Topic,
)
from services.core import BadRequest, Node, NotFound, Publisher, ServiceError, ServiceUnavailable
from services.core.waiting import wait_event
from services.sensors.audio import AudioRing
from services.sensors.backends import KINDS, Driver, Kind, make_driver
from services.sensors.calibration import ExtrinsicsStore, check_rigid
from services.sensors.depth import median_depth
from services.sensors.settings import SensorsSettings

log = logging.getLogger(__name__)

# canonical topic and its device placeholder, per kind
CANONICAL: dict[Kind, tuple[Topic, str]] = {
    "camera": (CAMERA_RGBD, "camera"), "tactile": (TACTILE_FRAME, "sensor"), "audio": (AUDIO_CHUNK, "mic"),
    "scale": (SCALE_READING, "scale"), "wrench": (WRENCH, "sensor"),
}
DEVICE_SETTING: dict[Kind, str] = {"camera": "camera", "tactile": "tactile", "audio": "mic", "scale": "scale",
                                   "wrench": "wrench"}


@dataclass
class Device:
    kind: Kind
    name: str
    driver: Driver
    publisher: Publisher
    frames: int = 0
    last_seen: float | None = None  # monotonic
    changed: asyncio.Event = field(default_factory=asyncio.Event)  # set on every message, for waiting queries

    def health(self) -> dict[str, Any]:
        age = None if self.last_seen is None else round(time.monotonic() - self.last_seen, 3)
        return {"backend": self.driver.backend, "frames": self.frames, "last_age_s": age}


async def wait_for(device: Device, ready: Callable[[], bool], timeout: float) -> bool:
    """Wait (up to `timeout`) until `ready()` holds, re-checking on each message from `device`."""
    deadline = time.monotonic() + timeout
    while not ready():
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return False
        device.changed.clear()
        if not await wait_event(device.changed, remaining):
            return ready()
    return True


class Sensors:
    def __init__(self, node: Node, settings: SensorsSettings) -> None:
        self.node, self.settings = node, settings
        self.devices: dict[Kind, Device] = {}
        self.extra_cameras: list[Device] = []  # streamed only (settings.extra_cameras)
        self.store = ExtrinsicsStore(settings.calibration_dir)
        self.extrinsics: Transform | None = None
        # depth only (colour is needed from the newest frame alone): 60 VGA frames are 74 MB, not 126
        self.depth: deque[np.ndarray] = deque(maxlen=settings.depth_history)
        self.latest_frame: RgbdFrame | None = None
        self.ring = AudioRing(settings.audio_buffer_s)

    # --- start and stop ------------------------------------------------------------------------------
    def start(self) -> None:
        """Connect every configured device (failing fast on a missing SDK or device), then declare topics
        and queries. Synchronous, so the service counts as alive only once all of this is done."""
        try:
            for kind in KINDS:
                backend = getattr(self.settings, f"{kind}_backend")
                if backend != "none":
                    self.devices[kind] = self._connect(kind, backend, getattr(self.settings, DEVICE_SETTING[kind]))
            if self.settings.camera_backend != "none":
                for name in self.settings.extra_cameras:
                    if name == self.settings.camera or name in (d.name for d in self.extra_cameras):
                        raise BadRequest(f"camera {name!r} is listed twice (camera, extra_cameras)")
                    self.extra_cameras.append(self._connect("camera", self.settings.camera_backend, name))
        except BaseException:
            self.close()
            raise
        if "camera" in self.devices:
            camera = self.devices["camera"].name
            self.extrinsics = self.store.load(camera)
            self.node.serve(DEPTH_FILTERED, self.depth_filtered, camera=camera)
            self.node.serve(SET_EXTRINSICS, self.set_extrinsics, camera=camera)
        if "audio" in self.devices:
            self.node.serve(AUDIO_WINDOW, self.audio_window, mic=self.devices["audio"].name)
        self.node.set_health_check(self.health)
        log.info("sensors up", extra={"devices": {k: (d.driver.backend, d.name) for k, d in self.devices.items()},
                                      "calibrated": self.extrinsics is not None})

    def _connect(self, kind: Kind, backend: str, name: str) -> Device:
        driver = make_driver(kind, backend, name, self.node)
        try:
            driver.connect()
        except BaseException:
            driver.close()  # whatever it opened before failing
            raise
        topic, param = CANONICAL[kind]
        return Device(kind, name, driver, self.node.publisher(topic, **{param: name}))

    async def run(self) -> None:
        """Pump every device until cancelled; a device that fails ends the service (the supervisor restarts it)."""
        async with asyncio.TaskGroup() as group:
            for device in self.devices.values():
                group.create_task(self._pump(device), name=f"sensors.{device.kind}")
            for device in self.extra_cameras:
                group.create_task(self._pump(device, ingest=False), name=f"sensors.camera.{device.name}")

    def close(self) -> None:
        for device in [*self.devices.values(), *self.extra_cameras]:
            device.driver.close()

    async def _pump(self, device: Device, ingest: bool = True) -> None:
        async for message in device.driver.frames():
            if ingest:  # the primary devices feed the depth history and the audio ring
                self._ingest(message)
            device.publisher.put(message)
            device.frames += 1
            device.last_seen = time.monotonic()
            device.changed.set()

    def _ingest(self, message: BaseModel) -> None:
        if isinstance(message, RgbdFrame):
            message.extrinsics = self.extrinsics  # frames carry the calibration current when they are published
            if self.depth and self.depth[-1].shape != message.depth.shape:
                self.depth.clear()  # a new camera mode: old frames no longer line up pixel for pixel
            self.depth.append(message.depth)
            self.latest_frame = message
        elif isinstance(message, AudioChunk):
            self.ring.write(message.pcm, message.sample_rate, message.stamp.t)

    # --- queries -------------------------------------------------------------------------------------
    def _device(self, kind: Kind, name: str) -> Device:
        device = self.devices[kind]
        if name != device.name:
            raise NotFound(f"no {kind} {name!r} here; this service drives {kind} {device.name!r}")
        return device

    async def depth_filtered(self, request: DepthFilterRequest) -> RgbdFrame:
        device = self._device("camera", request.camera)
        if request.frames > self.settings.depth_history:
            raise BadRequest(f"only the last {self.settings.depth_history} depth frames are kept "
                             "(TACTEX_SENSORS_DEPTH_HISTORY)")
        start = device.frames
        def enough() -> bool:
            return (device.frames - start if request.fresh else len(self.depth)) >= request.frames

        if not await wait_for(device, enough, self.settings.wait_for_data_s):
            given = device.frames - start if request.fresh else len(self.depth)
            raise ServiceUnavailable(f"camera {device.name!r} has given {given} of the "
                                     f"{request.frames} {'new ' if request.fresh else ''}depth frames asked for")
        depths, latest = list(self.depth)[-request.frames:], self.latest_frame  # taken together, on the loop
        assert latest is not None
        depth = await asyncio.to_thread(median_depth, depths)
        return RgbdFrame(stamp=latest.stamp, camera=device.name, rgb=latest.rgb, depth=depth,
                         intrinsics=latest.intrinsics, extrinsics=self.extrinsics)

    async def audio_window(self, request: AudioWindowRequest) -> AudioChunk:
        device = self._device("audio", request.mic)
        if request.seconds > self.settings.audio_buffer_s:
            raise BadRequest(f"only the last {self.settings.audio_buffer_s:g} s of audio are kept "
                             "(TACTEX_SENSORS_AUDIO_BUFFER_S)")
        window: list = []

        def ready() -> bool:
            pcm = self.ring.window(request.seconds, request.sample_rate)
            if pcm is not None:
                window.append(pcm)
            return pcm is not None

        if not await wait_for(device, ready, self.settings.wait_for_data_s):
            buffered = self.ring.available / self.ring.sample_rate if self.ring.sample_rate else 0.0
            raise ServiceUnavailable(f"mic {device.name!r} has buffered {buffered:.2f} s of the "
                                     f"{request.seconds:g} s asked for")
        pcm = window[-1]
        stamp = Stamp(t=self.ring.end_time - len(pcm) / request.sample_rate, frame_id=f"mic_{device.name}")
        return AudioChunk(stamp=stamp, mic=device.name, sample_rate=request.sample_rate, channels=pcm.shape[1],
                          pcm=pcm)

    async def set_extrinsics(self, update: ExtrinsicsUpdate) -> Transform:
        device = self._device("camera", update.camera)
        check_rigid(update.transform)
        await asyncio.to_thread(self.store.save, device.name, update.transform)
        self.extrinsics = update.transform
        log.info("extrinsics stored", extra={"camera": device.name, "path": str(self.store.path(device.name))})
        return update.transform

    # --- health --------------------------------------------------------------------------------------
    def health(self) -> tuple[HealthState, dict[str, Any]]:
        streams = [*self.devices.values(), *self.extra_cameras]
        details: dict[str, Any] = {f"{d.kind}/{d.name}": d.health() for d in streams}
        if "camera" in self.devices:
            details["calibrated"] = self.extrinsics is not None
            details[f"camera/{self.devices['camera'].name}"]["depth_frames_kept"] = len(self.depth)
        if "audio" in self.devices and self.ring.sample_rate:
            details[f"audio/{self.devices['audio'].name}"]["buffered_s"] = round(
                self.ring.available / self.ring.sample_rate, 3)
        now = time.monotonic()
        silent = [f"{d.kind}/{d.name}" for d in streams
                  if d.last_seen is None or now - d.last_seen > self.settings.stale_after_s]
        if silent:
            details["reason"] = f"no recent data from {', '.join(silent)}"
            return "degraded", details
        return "ok", details


async def main(node: Node, settings: SensorsSettings | None = None) -> None:
    sensors = Sensors(node, settings or SensorsSettings())
    try:
        sensors.start()
    except ServiceError as exc:
        log.error(exc.message)  # one clear line before the traceback: what is missing or misconfigured
        raise
    try:
        await sensors.run()
    finally:
        sensors.close()
