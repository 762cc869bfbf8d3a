"""Fake vendor SDK modules, just wide enough for the drivers' calls (LeRobot-style mock devices)."""

from __future__ import annotations

import time
from types import SimpleNamespace

import cv2
import numpy as np


# --- pyrealsense2 -----------------------------------------------------------------------------------
class _Frame:
    def __init__(self, data: np.ndarray) -> None:
        self.data = data

    def get_data(self) -> np.ndarray:
        return self.data

    def __bool__(self) -> bool:
        return True


class _Frameset:
    def __init__(self, color: np.ndarray, depth: np.ndarray, aligned: bool = False) -> None:
        self.color, self.depth, self.aligned = color, depth, aligned

    def get_color_frame(self) -> _Frame:
        return _Frame(self.color)

    def get_depth_frame(self) -> _Frame:
        return _Frame(self.depth)


def fake_realsense(serials: list[str], width: int = 64, height: int = 48, depth_scale: float = 0.001,
                   raw_depth: int = 1000) -> SimpleNamespace:
    rs = SimpleNamespace(calls=[])
    rs.camera_info = SimpleNamespace(serial_number="serial_number")
    rs.stream = SimpleNamespace(color="color", depth="depth")
    rs.format = SimpleNamespace(rgb8="rgb8", z16="z16")

    class Device:
        def __init__(self, serial: str) -> None:
            self.serial = serial

        def get_info(self, what: str) -> str:
            assert what == "serial_number"
            return self.serial

        def first_depth_sensor(self) -> SimpleNamespace:
            return SimpleNamespace(get_depth_scale=lambda: depth_scale)

    class Config:
        def enable_device(self, serial: str) -> None:
            rs.calls.append(("enable_device", serial))

        def enable_stream(self, stream: str, w: int, h: int, fmt: str, fps: int) -> None:
            rs.calls.append(("enable_stream", stream, w, h, fmt, fps))

    intrinsics = SimpleNamespace(width=width, height=height, fx=600.0, fy=601.0, ppx=width / 2, ppy=height / 2,
                                 coeffs=[0.1, 0.0, 0.0, 0.0, 0.0])
    profile = SimpleNamespace(
        get_device=lambda: Device(serials[0]),
        get_stream=lambda s: SimpleNamespace(as_video_stream_profile=lambda: SimpleNamespace(
            get_intrinsics=lambda: intrinsics)))

    class Pipeline:
        def start(self, config: Config) -> SimpleNamespace:
            rs.calls.append(("start",))
            return profile

        def wait_for_frames(self, timeout_ms: int) -> _Frameset:
            time.sleep(1 / 30)  # the camera's frame period: a fake that never waits would spin a core
            color = np.full((height, width, 3), 7, np.uint8)
            return _Frameset(color, np.full((height, width), raw_depth, np.uint16))

        def stop(self) -> None:
            rs.calls.append(("stop",))

    class Align:
        def __init__(self, to: str) -> None:
            rs.calls.append(("align", to))

        def process(self, frames: _Frameset) -> _Frameset:
            return _Frameset(frames.color, frames.depth, aligned=True)

    rs.context = lambda: SimpleNamespace(query_devices=lambda: [Device(s) for s in serials])
    rs.config, rs.pipeline, rs.align = Config, Pipeline, Align
    return rs


# --- cv2 capture ------------------------------------------------------------------------------------
def fake_cv2(openable: set[int | str], frame: np.ndarray) -> SimpleNamespace:
    """Real cv2 image functions, a fake VideoCapture that opens only `openable` sources."""
    opened: list[int | str] = []

    class VideoCapture:
        def __init__(self, source: int | str) -> None:
            self.source, self.open = source, source in openable
            opened.append(source)

        def isOpened(self) -> bool:  # noqa: N802 - OpenCV's name
            return self.open

        def set(self, prop: int, value: float) -> bool:
            return True

        def read(self) -> tuple[bool, np.ndarray | None]:
            return (True, frame.copy()) if self.open else (False, None)

        def release(self) -> None:
            self.open = False

    return SimpleNamespace(VideoCapture=VideoCapture, opened=opened, resize=cv2.resize, cvtColor=cv2.cvtColor,
                           INTER_AREA=cv2.INTER_AREA, COLOR_BGR2RGB=cv2.COLOR_BGR2RGB, CAP_PROP_FPS=cv2.CAP_PROP_FPS)


# --- sounddevice ------------------------------------------------------------------------------------
def fake_sounddevice(inputs: list[str]) -> SimpleNamespace:
    sd = SimpleNamespace(streams=[])

    class PortAudioError(Exception):
        pass

    def query_devices(device: int | str | None = None, kind: str | None = None) -> dict:
        if device is not None and device not in inputs:
            raise ValueError(f"No input device matching {device!r}")
        return {"name": inputs[0] if inputs else "default", "max_input_channels": 2}

    class InputStream:
        def __init__(self, *, samplerate: int, channels: int, dtype: str, blocksize: int, device: object,
                     callback: object) -> None:
            self.samplerate, self.channels, self.dtype, self.blocksize = samplerate, channels, dtype, blocksize
            self.callback, self.active = callback, False
            sd.streams.append(self)

        def start(self) -> None:
            self.active = True

        def stop(self) -> None:
            self.active = False

        def close(self) -> None:
            pass

    sd.PortAudioError, sd.query_devices, sd.InputStream = PortAudioError, query_devices, InputStream
    return sd


# --- pyserial ---------------------------------------------------------------------------------------
def fake_serial(ports: dict[str, list[bytes]]) -> SimpleNamespace:
    """`ports` maps a port name to the lines the scale will send; an empty bytes is a read timeout."""

    class SerialException(OSError):
        pass

    class Serial:
        def __init__(self, port: str, baudrate: int, timeout: float) -> None:
            if port not in ports:
                raise SerialException(f"could not open port {port}: No such file or directory")
            self.lines, self.written, self.closed = list(ports[port]), [], False

        def readline(self) -> bytes:
            return self.lines.pop(0) if self.lines else b""

        def write(self, data: bytes) -> int:
            self.written.append(data)
            return len(data)

        def close(self) -> None:
            self.closed = True

    return SimpleNamespace(Serial=Serial, SerialException=SerialException)
