"""A laboratory scale on a serial line (pyserial): one reading per line, e.g. `12.3 g` or `ST,GS,+  12.30 g`.

Status prefixes follow the common A&D/Ohaus convention: `ST` stable, `US` unstable, `OL` overload.
"""

from __future__ import annotations

import re
import time

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import Stamp
from schemas.sensors import ScaleReading
from services.sensors.backends import register
from services.sensors.backends.base import BlockingDriver, DeviceUnavailable, require

_LINE = re.compile(r"^\s*(?:(?P<status>ST|US|OL|QT)\s*,\s*)?(?:(?:GS|NT|TR)\s*,\s*)?"
                   r"(?P<value>[+-]?\s*\d+(?:\.\d*)?)\s*(?P<unit>kg|mg|g|oz|lb)?\s*(?P<unsure>\?)?\s*$", re.I)
_TO_GRAMS = {"g": 1.0, "kg": 1000.0, "mg": 0.001, "oz": 28.349523125, "lb": 453.59237}


def parse_line(line: str) -> tuple[float, bool] | None:
    """(grams, stable) from one line of the scale, None for lines that are not readings (or overload)."""
    match = _LINE.match(line)
    if match is None or (match["status"] or "").upper() == "OL":
        return None
    grams = float(match["value"].replace(" ", "")) * _TO_GRAMS[(match["unit"] or "g").lower()]
    stable = (match["status"] or "ST").upper() != "US" and match["unsure"] is None
    return grams, stable


class SerialScaleConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_SCALE_", extra="ignore")

    port: str = "/dev/ttyUSB0"
    baudrate: int = Field(9600, gt=0)
    timeout_s: float = Field(0.5, gt=0, description="readline timeout, so closing never waits long")
    poll: str | None = Field(None, description="sent before each read, for scales that answer on request (e.g. Q)")


@register("scale", "scale", SerialScaleConfig)
class SerialScale(BlockingDriver):
    def connect(self) -> None:
        serial = require("serial", "pyserial", "scale")
        try:
            self._port = serial.Serial(self.config.port, self.config.baudrate, timeout=self.config.timeout_s)
        except (serial.SerialException, OSError) as exc:
            raise DeviceUnavailable(f"the scale backend cannot open serial port {self.config.port!r}: {exc}") from exc
        self._seq = 0

    def read(self) -> ScaleReading | None:
        if self.config.poll:
            self._port.write((self.config.poll + "\r\n").encode())
        raw = self._port.readline()
        if not raw:
            return None  # timeout: nothing on the line yet
        parsed = parse_line(raw.decode("ascii", errors="replace"))
        if parsed is None:
            return None
        self._seq += 1
        grams, stable = parsed
        return ScaleReading(stamp=Stamp(t=time.time(), seq=self._seq, frame_id=f"scale_{self.device}"),
                            scale=self.device, grams=grams, stable=stable)

    def release(self) -> None:
        port, self._port = getattr(self, "_port", None), None
        if port is not None:
            port.close()
