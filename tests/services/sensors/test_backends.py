"""Each real backend at its SDK boundary, with fake SDK modules in place of the vendor packages."""

from __future__ import annotations

import asyncio
import sys

import numpy as np
import pytest

from schemas.sensors import AudioChunk, RgbdFrame, ScaleReading, TactileFrame
from services.core import BadRequest
from services.sensors.backends import REGISTRY, DeviceUnavailable, make_driver
from services.sensors.backends.gelsight import GelSightConfig
from services.sensors.backends.microphone import MicrophoneConfig
from services.sensors.backends.realsense import RealSenseConfig
from services.sensors.backends.scale import SerialScaleConfig, parse_line
from tests.services.sensors import fakes


def test_registry_has_every_backend_and_refuses_unknown_ones() -> None:
    assert {("camera", "sim"), ("camera", "realsense"), ("tactile", "gelsight"), ("audio", "microphone"),
            ("scale", "scale"), ("wrench", "sim")} <= set(REGISTRY)
    with pytest.raises(BadRequest, match="no camera backend 'kinect'; available: realsense, sim"):
        make_driver("camera", "kinect", "table")


@pytest.mark.parametrize(("kind", "backend", "module", "package"), [
    ("camera", "realsense", "pyrealsense2", "pyrealsense2"),
    ("tactile", "gelsight", "cv2", "opencv-python-headless"),
    ("audio", "microphone", "sounddevice", "sounddevice"),
    ("scale", "scale", "serial", "pyserial"),
])
def test_a_missing_sdk_names_the_package(monkeypatch: pytest.MonkeyPatch, kind: str, backend: str, module: str,
                                        package: str) -> None:
    monkeypatch.setitem(sys.modules, module, None)  # makes `import module` fail, installed or not
    driver = make_driver(kind, backend, "dev")
    with pytest.raises(DeviceUnavailable, match=f"needs the Python package '{package}' \\(pip install {package}\\)"):
        driver.connect()


# --- RealSense ----------------------------------------------------------------------------------------
async def test_realsense_aligns_depth_to_colour_in_metres(monkeypatch: pytest.MonkeyPatch) -> None:
    rs = fakes.fake_realsense(["123"], depth_scale=0.00025, raw_depth=2000)
    monkeypatch.setitem(sys.modules, "pyrealsense2", rs)
    driver = make_driver("camera", "realsense", "table", config=RealSenseConfig(serial="123", width=64, height=48))
    driver.connect()
    assert ("enable_device", "123") in rs.calls and ("align", "color") in rs.calls
    assert ("enable_stream", "color", 64, 48, "rgb8", 30) in rs.calls
    assert ("enable_stream", "depth", 64, 48, "z16", 30) in rs.calls
    frame = await anext(driver.frames())
    assert isinstance(frame, RgbdFrame) and frame.camera == "table"
    assert frame.depth.dtype == np.float32 and frame.depth.shape == (48, 64)
    assert frame.depth[0, 0] == pytest.approx(0.5)  # 2000 × 0.25 mm
    assert frame.intrinsics.fx == 600.0 and frame.intrinsics.cx == 32.0 and frame.intrinsics.distortion[0] == 0.1
    driver.close()
    assert rs.calls[-1] == ("stop",)


def test_realsense_without_a_camera_or_with_the_wrong_serial(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrealsense2", fakes.fake_realsense([]))
    with pytest.raises(DeviceUnavailable, match="no RealSense camera connected"):
        make_driver("camera", "realsense", "table", config=RealSenseConfig()).connect()
    monkeypatch.setitem(sys.modules, "pyrealsense2", fakes.fake_realsense(["111"]))
    with pytest.raises(DeviceUnavailable, match="no RealSense camera with serial '999'; connected: \\['111'\\]"):
        make_driver("camera", "realsense", "table", config=RealSenseConfig(serial="999")).connect()


# --- GelSight ------------------------------------------------------------------------------------------
def test_gelsight_opens_by_index_or_path_and_gives_512_rgb(monkeypatch: pytest.MonkeyPatch) -> None:
    bgr = np.zeros((240, 320, 3), np.uint8)
    bgr[..., 0] = 200  # blue in OpenCV's order
    cv2 = fakes.fake_cv2({2, "/dev/video-gel"}, bgr)
    monkeypatch.setitem(sys.modules, "cv2", cv2)
    for device, source in (("2", 2), ("/dev/video-gel", "/dev/video-gel")):
        driver = make_driver("tactile", "gelsight", "gelsight", config=GelSightConfig(device=device))
        driver.connect()
        assert cv2.opened[-1] == source
        frame = driver.read()
        assert isinstance(frame, TactileFrame) and frame.image.shape == (512, 512, 3)
        assert frame.image[0, 0].tolist() == [0, 0, 200] and frame.sensor == "gelsight"
        driver.close()
    with pytest.raises(DeviceUnavailable, match="cannot open capture device '5'"):
        make_driver("tactile", "gelsight", "gelsight", config=GelSightConfig(device="5")).connect()


# --- microphone ---------------------------------------------------------------------------------------
def test_microphone_callback_blocks_become_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    sd = fakes.fake_sounddevice(["contact-mic"])
    monkeypatch.setitem(sys.modules, "sounddevice", sd)
    config = MicrophoneConfig(device="contact-mic", sample_rate=48000, channels=2, block=480)
    driver = make_driver("audio", "microphone", "gripper", config=config)
    driver.connect()
    stream = sd.streams[-1]
    assert stream.active and (stream.samplerate, stream.channels, stream.dtype) == (48000, 2, "float32")
    block = np.linspace(-0.5, 0.5, 960, dtype=np.float32).reshape(480, 2)
    stream.callback(block, 480, None, None)
    block[:] = 0  # PortAudio reuses its buffer: the driver must have copied
    chunk = driver.read()
    assert isinstance(chunk, AudioChunk) and chunk.mic == "gripper" and chunk.sample_rate == 48000
    assert chunk.pcm.shape == (480, 2) and chunk.pcm[0, 0] == pytest.approx(-0.5)
    driver.close()
    assert not stream.active
    with pytest.raises(DeviceUnavailable, match="no input device 'usb-mic'"):
        make_driver("audio", "microphone", "gripper", config=MicrophoneConfig(device="usb-mic")).connect()


# --- serial scale -------------------------------------------------------------------------------------
@pytest.mark.parametrize(("line", "expected"), [
    ("12.3 g\r\n", (12.3, True)), ("ST,GS,+  12.30 g", (12.3, True)), ("US,GS,-   0.40 g", (-0.4, False)),
    ("0.125 kg", (125.0, True)), ("  15.0 g ?", (15.0, False)), ("7", (7.0, True)),
    ("OL,GS,+ 9999.9 g", None), ("hello", None), ("", None),
])
def test_scale_lines(line: str, expected: tuple[float, bool] | None) -> None:
    parsed = parse_line(line)
    if expected is None:
        assert parsed is None
    else:
        assert parsed is not None and parsed[0] == pytest.approx(expected[0]) and parsed[1] == expected[1]


def test_serial_scale_reads_lines_and_names_a_missing_port(monkeypatch: pytest.MonkeyPatch) -> None:
    lines = [b"", b"junk\r\n", b"ST,GS,+ 42.5 g\r\n"]
    monkeypatch.setitem(sys.modules, "serial", fakes.fake_serial({"/dev/ttyS9": lines}))
    driver = make_driver("scale", "scale", "table", config=SerialScaleConfig(port="/dev/ttyS9", poll="Q"))
    driver.connect()
    assert driver.read() is None and driver.read() is None  # a timeout, then a line that is no reading
    reading = driver.read()
    assert isinstance(reading, ScaleReading) and reading.grams == pytest.approx(42.5) and reading.scale == "table"
    assert driver._port.written[-1] == b"Q\r\n"
    driver.close()
    with pytest.raises(DeviceUnavailable, match="cannot open serial port '/dev/ttyUSB7'"):
        make_driver("scale", "scale", "table", config=SerialScaleConfig(port="/dev/ttyUSB7")).connect()


async def test_a_device_that_fails_mid_stream_ends_the_stream_with_device_lost(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from services.sensors.backends import DeviceLost

    cv2 = fakes.fake_cv2({0}, np.zeros((512, 512, 3), np.uint8))
    monkeypatch.setitem(sys.modules, "cv2", cv2)
    driver = make_driver("tactile", "gelsight", "gelsight", config=GelSightConfig(device="0"))
    driver.connect()
    stream = driver.frames()
    assert isinstance(await anext(stream), TactileFrame)
    driver._capture.open = False  # unplugged: every read fails from now on
    with pytest.raises(DeviceLost, match="stopped delivering frames"):
        await asyncio.wait_for(_drain(stream), 5)
    driver.close()


async def _drain(stream) -> None:  # noqa: ANN001
    async for _ in stream:
        pass
