"""GelSight (Mini) through an OpenCV capture: a UVC camera by index or a device/video path, 512×512 RGB."""

from __future__ import annotations

import time

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import Stamp
from schemas.sensors import TactileFrame
from services.sensors.backends import register
from services.sensors.backends.base import BlockingDriver, DeviceLost, DeviceUnavailable, require

SIZE = 512  # TactEx's SSIM and marker thresholds are defined on 512×512 frames


class GelSightConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_GELSIGHT_", extra="ignore")

    device: str = Field("0", description="capture index (e.g. 0) or a path such as /dev/video2")
    fps: float = Field(25.0, gt=0)


@register("tactile", "gelsight", GelSightConfig)
class GelSightSensor(BlockingDriver):
    capacity = 2

    def connect(self) -> None:
        cv2 = self._cv2 = require("cv2", "opencv-python-headless", "gelsight")
        source = int(self.config.device) if self.config.device.isdigit() else self.config.device
        self._capture = cv2.VideoCapture(source)
        if not self._capture.isOpened():
            self._capture.release()
            raise DeviceUnavailable(f"the gelsight backend cannot open capture device {self.config.device!r}")
        self._capture.set(cv2.CAP_PROP_FPS, self.config.fps)
        self._seq = 0
        self._failures = 0

    def read(self) -> TactileFrame | None:
        cv2 = self._cv2
        ok, bgr = self._capture.read()
        if not ok or bgr is None:
            self._failures += 1
            if self._failures >= 25:  # about a second of nothing: unplugged, not a dropped frame
                raise DeviceLost(f"GelSight capture {self.config.device!r} stopped delivering frames")
            time.sleep(0.04)
            return None
        self._failures = 0
        if bgr.shape[:2] != (SIZE, SIZE):
            bgr = cv2.resize(bgr, (SIZE, SIZE), interpolation=cv2.INTER_AREA)
        self._seq += 1
        return TactileFrame(stamp=Stamp(t=time.time(), seq=self._seq, frame_id=f"tactile_{self.device}"),
                            sensor=self.device, image=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))

    def release(self) -> None:
        capture, self._capture = getattr(self, "_capture", None), None
        if capture is not None:
            capture.release()
