"""The service with hardware backends (fake SDKs in this process) publishes the same canonical topics and
answers the same queries as with the rig: downstream cannot tell them apart."""

from __future__ import annotations

import asyncio
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from schemas.sensors import AudioWindowRequest, DepthFilterRequest
from schemas.topics import AUDIO_CHUNK, AUDIO_WINDOW, CAMERA_RGBD, DEPTH_FILTERED
from services.core import Node
from services.sensors.service import Sensors
from services.sensors.settings import SensorsSettings
from tests.conftest import Bus
from tests.services.sensors import fakes


async def test_realsense_and_microphone_behind_the_canonical_interface(
        bus: Bus, node: Node, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrealsense2", fakes.fake_realsense(["42"], raw_depth=800))
    sd = fakes.fake_sounddevice(["contact-mic"])
    monkeypatch.setitem(sys.modules, "sounddevice", sd)
    monkeypatch.setenv("TACTEX_SENSORS_REALSENSE_WIDTH", "64")
    monkeypatch.setenv("TACTEX_SENSORS_REALSENSE_HEIGHT", "48")
    monkeypatch.setenv("TACTEX_SENSORS_MICROPHONE_SAMPLE_RATE", "48000")
    settings = SensorsSettings(camera_backend="realsense", audio_backend="microphone", tactile_backend="none",
                               scale_backend="none", wrench_backend="none", calibration_dir=tmp_path)
    frames = node.subscribe(CAMERA_RGBD, camera="table")
    chunks = node.subscribe(AUDIO_CHUNK, mic="gripper")
    service_node = Node("sensors", bus.settings())
    sensors = Sensors(service_node, settings)
    sensors.start()
    task = asyncio.create_task(sensors.run())
    stop = threading.Event()

    def feed() -> None:  # PortAudio's side: 10 ms blocks of a 1 kHz tone, in real time
        t = 0
        while not stop.is_set():
            n = np.arange(t, t + 480)
            sd.streams[-1].callback((0.25 * np.sin(2 * np.pi * 1000 * n / 48000)).astype(np.float32)[:, None],
                                    480, None, None)
            t += 480
            stop.wait(0.01)

    feeder = threading.Thread(target=feed, daemon=True)
    feeder.start()
    try:
        frame = await asyncio.wait_for(frames.recv(), 5)
        assert frame.depth.shape == (48, 64) and frame.depth[0, 0] == pytest.approx(0.8)
        assert (await asyncio.wait_for(chunks.recv(), 5)).sample_rate == 48000
        filtered = await node.call(DEPTH_FILTERED, DepthFilterRequest(frames=5), camera="table")
        assert filtered.depth[10, 10] == pytest.approx(0.8) and filtered.intrinsics.fx == 600.0
        window = await node.call(AUDIO_WINDOW, AudioWindowRequest(seconds=0.5, sample_rate=16000), mic="gripper")
        assert window.pcm.shape == (8000, 1) and np.abs(window.pcm).max() == pytest.approx(0.25, abs=0.02)
    finally:
        stop.set()
        task.cancel()
        await asyncio.gather(task, return_exceptions=True)
        sensors.close()
        service_node.close()
    for _ in range(50):  # the reader thread releases the device once its current read returns
        if not sd.streams[-1].active:
            break
        await asyncio.sleep(0.02)
    assert not sd.streams[-1].active
