"""Intel RealSense RGB-D camera through pyrealsense2: colour + depth, depth aligned to colour, metres."""

from __future__ import annotations

import time

import numpy as np
from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import Stamp
from schemas.sensors import CameraIntrinsics, RgbdFrame
from services.sensors.backends import register
from services.sensors.backends.base import BlockingDriver, DeviceUnavailable, require


class RealSenseConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_REALSENSE_", extra="ignore")

    serial: str | None = Field(None, description="which camera; default: the only one connected")
    width: int = Field(1280, gt=0)  # TactEx ran the D4xx at 1280×720, 30 fps
    height: int = Field(720, gt=0)
    fps: int = Field(30, gt=0)
    timeout_ms: int = Field(2000, gt=0)


@register("camera", "realsense", RealSenseConfig)
class RealSenseCamera(BlockingDriver):
    capacity = 2

    def connect(self) -> None:
        rs = self._rs = require("pyrealsense2", "pyrealsense2", "realsense")
        cfg = self.config
        serials = [d.get_info(rs.camera_info.serial_number) for d in rs.context().query_devices()]
        if not serials:
            raise DeviceUnavailable("the realsense backend found no RealSense camera connected")
        if cfg.serial is not None and cfg.serial not in serials:
            raise DeviceUnavailable(f"no RealSense camera with serial {cfg.serial!r}; connected: {serials}")
        config = rs.config()
        if cfg.serial is not None:
            config.enable_device(cfg.serial)
        config.enable_stream(rs.stream.color, cfg.width, cfg.height, rs.format.rgb8, cfg.fps)
        config.enable_stream(rs.stream.depth, cfg.width, cfg.height, rs.format.z16, cfg.fps)
        self._pipeline = rs.pipeline()
        try:
            profile = self._pipeline.start(config)
        except RuntimeError as exc:  # the SDK's way of saying the mode or device is not available
            raise DeviceUnavailable(f"RealSense {cfg.width}×{cfg.height}@{cfg.fps} could not start: {exc}") from exc
        self._depth_scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        intr = profile.get_stream(rs.stream.color).as_video_stream_profile().get_intrinsics()
        self._intrinsics = CameraIntrinsics(width=intr.width, height=intr.height, fx=intr.fx, fy=intr.fy,
                                            cx=intr.ppx, cy=intr.ppy, distortion=[float(c) for c in intr.coeffs])
        # Depth is re-projected into the colour camera, so intrinsics are the colour stream's.
        self._align = rs.align(rs.stream.color)
        self._seq = 0

    def read(self) -> RgbdFrame | None:
        try:
            frames = self._pipeline.wait_for_frames(self.config.timeout_ms)
        except RuntimeError:  # a timeout; the pump tries again
            return None
        aligned = self._align.process(frames)
        color, depth = aligned.get_color_frame(), aligned.get_depth_frame()
        if not color or not depth:
            return None
        rgb = np.array(np.asanyarray(color.get_data()), dtype=np.uint8)  # a copy: the SDK reuses its buffer
        metres = np.asanyarray(depth.get_data()).astype(np.float32) * np.float32(self._depth_scale)
        self._seq += 1
        # Host time, not the device clock: every stream of the platform stamps in one time base.
        return RgbdFrame(stamp=Stamp(t=time.time(), seq=self._seq, frame_id=f"camera_{self.device}"),
                         camera=self.device, rgb=rgb, depth=metres, intrinsics=self._intrinsics)

    def release(self) -> None:
        pipeline, self._pipeline = getattr(self, "_pipeline", None), None
        if pipeline is not None:
            try:
                pipeline.stop()
            except RuntimeError:
                pass  # already stopped
