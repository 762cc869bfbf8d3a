"""A contact microphone through sounddevice (PortAudio): an InputStream callback hands blocks to the reader."""

from __future__ import annotations

import queue
import time

import numpy as np
from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import Stamp
from schemas.sensors import AudioChunk
from services.sensors.backends import register
from services.sensors.backends.base import BlockingDriver, DeviceUnavailable, require


class MicrophoneConfig(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_MICROPHONE_", extra="ignore")

    device: str | None = Field(None, description="PortAudio device name or index; default: the system input")
    sample_rate: int = Field(44100, gt=0)
    channels: int = Field(1, gt=0)
    block: int = Field(1024, gt=0, description="frames per callback (~23 ms at 44.1 kHz)")


@register("audio", "microphone", MicrophoneConfig)
class Microphone(BlockingDriver):
    capacity = 256  # audio is a stream: the ring buffer needs every block, not only the newest

    def connect(self) -> None:
        sd = require("sounddevice", "sounddevice", "microphone")
        cfg = self.config
        device: int | str | None = int(cfg.device) if cfg.device is not None and cfg.device.isdigit() else cfg.device
        try:
            sd.query_devices(device, kind="input")
        except (ValueError, sd.PortAudioError) as exc:
            raise DeviceUnavailable(f"the microphone backend found no input device {cfg.device!r}: {exc}") from exc
        self._blocks: queue.Queue[tuple[float, np.ndarray]] = queue.Queue(maxsize=self.capacity)
        self.overflows = 0
        self._seq = 0
        self._stream = sd.InputStream(samplerate=cfg.sample_rate, channels=cfg.channels, dtype="float32",
                                      blocksize=cfg.block, device=device, callback=self._callback)
        self._stream.start()

    def _callback(self, indata: np.ndarray, frames: int, time_info: object, status: object) -> None:
        # PortAudio's thread: copy out (indata is reused) and never block.
        if status:
            self.overflows += 1
        t_first = time.time() - frames / self.config.sample_rate
        try:
            self._blocks.put_nowait((t_first, indata.copy()))
        except queue.Full:
            self.overflows += 1

    def read(self) -> AudioChunk | None:
        try:
            t_first, pcm = self._blocks.get(timeout=0.1)  # short, so closing finds the reader between reads
        except queue.Empty:
            return None
        self._seq += 1
        return AudioChunk(stamp=Stamp(t=t_first, seq=self._seq, frame_id=f"mic_{self.device}"), mic=self.device,
                          sample_rate=self.config.sample_rate, channels=pcm.shape[1], pcm=pcm.astype(np.float32))

    def release(self) -> None:
        stream, self._stream = getattr(self, "_stream", None), None
        if stream is not None:
            stream.stop()
            stream.close()
