"""The sensors service over a real Zenoh session with the real rig (fast mode), sim backend."""

from __future__ import annotations

import asyncio
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from schemas.base import Transform
from schemas.health import HealthQuery
from schemas.sensors import AudioWindowRequest, DepthFilterRequest, ExtrinsicsUpdate
from schemas.topics import (
    AUDIO_CHUNK,
    AUDIO_WINDOW,
    CAMERA_RGBD,
    DEPTH_FILTERED,
    HEALTH,
    SET_EXTRINSICS,
    TACTILE_FRAME,
    WRENCH,
)
from services.core import BadRequest, Node, NotFound, ServiceUnavailable
from tests.conftest import ROOT, Bus, wait_alive, wait_gone

pytestmark = pytest.mark.slow

PATCH = (slice(400, 460), slice(20, 100))  # bare table in the bottom-left corner of the fruit_market view


@pytest.fixture
async def rig(bus: Bus, node: Node) -> None:
    bus.spawn("-m", "sim_rig", env={"TACTEX_RIG_MODE": "fast", "TACTEX_RIG_SCENE": "fruit_market",
                                    "TACTEX_RIG_CAMERA_HZ": "30"})
    await wait_alive(node, "rig", timeout=30)


def start_sensors(bus: Bus, calibration: Path) -> subprocess.Popen:
    return bus.spawn("-m", "services.sensors", env={"TACTEX_SENSORS_CALIBRATION_DIR": str(calibration)})


def detrended_std(depth: np.ndarray) -> float:
    """Std of a patch about its best quadratic surface: the table is a tilted plane, the rest is noise."""
    patch = depth[PATCH].astype(np.float64)
    yy, xx = np.mgrid[:patch.shape[0], :patch.shape[1]]
    basis = np.stack([np.ones_like(xx), xx, yy, xx * xx, xx * yy, yy * yy], -1).reshape(-1, 6)
    coef, *_ = np.linalg.lstsq(basis, patch.ravel(), rcond=None)
    return float((patch.ravel() - basis @ coef).std())


async def test_canonical_streams_filtered_depth_audio_window_and_errors(rig: None, bus: Bus, node: Node,
                                                                       tmp_path: Path) -> None:
    frames = node.subscribe(CAMERA_RGBD, camera="table")
    tactile = node.subscribe(TACTILE_FRAME, sensor="gelsight")
    audio = node.subscribe(AUDIO_CHUNK, mic="gripper")
    wrench = node.subscribe(WRENCH, sensor="wrist")
    start_sensors(bus, tmp_path)
    instance = await wait_alive(node, "sensors")

    frame = await asyncio.wait_for(frames.recv(), 15)
    assert frame.rgb.shape == (480, 640, 3) and frame.depth.shape == (480, 640)
    assert frame.intrinsics.fx == pytest.approx(615.0) and frame.extrinsics is None  # not calibrated yet
    assert (await asyncio.wait_for(tactile.recv(), 10)).image.shape[2] == 3
    assert (await asyncio.wait_for(audio.recv(), 10)).sample_rate == 44100
    assert len((await asyncio.wait_for(wrench.recv(), 10)).force) == 3

    filtered = await node.call(DEPTH_FILTERED, DepthFilterRequest(frames=10), camera="table")
    single = detrended_std(frame.depth)
    assert filtered.depth.shape == (480, 640) and filtered.depth.dtype == np.float32
    print(f"depth noise on the table patch: single {single * 1e3:.3f} mm, "
          f"median of 10 {detrended_std(filtered.depth) * 1e3:.3f} mm")
    assert detrended_std(filtered.depth) < 0.7 * single
    # fresh (the default) waits for frames captured after the request; the newest buffered frame is older
    stale = await node.call(DEPTH_FILTERED, DepthFilterRequest(frames=10, fresh=False), camera="table")
    fresh = await node.call(DEPTH_FILTERED, DepthFilterRequest(frames=10), camera="table")
    assert fresh.stamp.t > stale.stamp.t

    window = await node.call(AUDIO_WINDOW, AudioWindowRequest(seconds=1.0, sample_rate=16000), mic="gripper")
    assert window.sample_rate == 16000 and window.pcm.shape == (16000, 1) and window.pcm.dtype == np.float32
    assert window.duration_s == pytest.approx(1.0)

    health = await node.call(HEALTH, HealthQuery(), service="sensors", instance=instance)
    assert health.details["camera/table"]["frames"] > 0 and health.details["camera/table"]["backend"] == "sim"
    assert health.details["camera/table"]["last_age_s"] < 5 and health.details["calibrated"] is False
    assert health.details["audio/gripper"]["buffered_s"] >= 1.0
    assert health.state == "degraded" and "scale/table" in health.details["reason"]  # fruit_market has no scale

    with pytest.raises(ServiceUnavailable, match="no service answers"):  # nobody drives a camera "nope"
        await node.call(DEPTH_FILTERED, DepthFilterRequest(camera="nope"), camera="nope", timeout=0.5)
    with pytest.raises(NotFound, match="no camera 'nope'"):
        await node.call(DEPTH_FILTERED, DepthFilterRequest(camera="nope"), camera="table")
    with pytest.raises(NotFound, match="no camera 'nope'"):
        await node.call(SET_EXTRINSICS, ExtrinsicsUpdate(camera="nope", transform=Transform(parent="base",
                                                                                           child="x")),
                        camera="table")
    skewed = Transform(parent="base", child="camera_table", matrix=np.diag([2.0, 2.0, 2.0, 1.0]).tolist())
    with pytest.raises(BadRequest, match="orthonormal"):
        await node.call(SET_EXTRINSICS, ExtrinsicsUpdate(transform=skewed), camera="table")


async def test_extrinsics_reach_frames_and_survive_a_restart(rig: None, bus: Bus, node: Node,
                                                             tmp_path: Path) -> None:
    frames = node.subscribe(CAMERA_RGBD, camera="table")
    proc = start_sensors(bus, tmp_path)
    await wait_alive(node, "sensors")
    c, s = np.cos(0.3), np.sin(0.3)
    matrix = [[c, -s, 0, 0.5], [s, c, 0, -0.1], [0, 0, 1, 0.8], [0, 0, 0, 1]]
    sent = Transform(parent="base", child="camera_table", matrix=matrix, residual_rotation_deg=0.1)
    stored = await node.call(SET_EXTRINSICS, ExtrinsicsUpdate(transform=sent), camera="table")
    assert stored == sent
    await asyncio.wait_for(frames.recv(), 10)  # may predate the update
    assert (await asyncio.wait_for(frames.recv(), 10)).extrinsics == sent
    assert (await node.call(DEPTH_FILTERED, DepthFilterRequest(frames=3), camera="table")).extrinsics == sent
    assert list(tmp_path.glob("*.tmp")) == [] and len(list(tmp_path.glob("*.json"))) == 1

    proc.terminate()
    assert proc.wait(timeout=10) == 0
    await wait_gone(node, "sensors")
    start_sensors(bus, tmp_path)
    await wait_alive(node, "sensors")
    await asyncio.wait_for(frames.recv(), 10)
    assert (await asyncio.wait_for(frames.recv(), 10)).extrinsics == sent


async def test_a_missing_sdk_stops_the_service_with_a_clear_message(bus: Bus) -> None:
    env = {**bus.env, "TACTEX_SENSORS_CAMERA_BACKEND": "realsense", **{
        f"TACTEX_SENSORS_{kind}_BACKEND": "none" for kind in ("TACTILE", "AUDIO", "SCALE", "WRENCH")}}
    proc = await asyncio.to_thread(subprocess.run, [sys.executable, "-m", "services.sensors"], cwd=ROOT, env=env,
                                   capture_output=True, text=True, timeout=30)
    assert proc.returncode != 0
    assert "needs the Python package 'pyrealsense2' (pip install pyrealsense2)" in proc.stderr + proc.stdout
