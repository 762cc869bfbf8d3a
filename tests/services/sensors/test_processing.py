"""Depth median, audio ring buffer and windows, extrinsics storage: the service's logic without a bus."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from schemas.base import Transform
from services.core import BadRequest
from services.sensors.audio import AudioRing
from services.sensors.calibration import ExtrinsicsStore, check_rigid
from services.sensors.depth import median_depth


def test_median_depth_matches_nanmedian_and_leaves_out_invalid_pixels() -> None:
    rng = np.random.default_rng(0)
    frames = [rng.uniform(0.5, 1.0, (30, 40)).astype(np.float32) for _ in range(10)]
    for i, f in enumerate(frames):
        f[rng.random(f.shape) < 0.3] = 0  # holes, as a stereo camera leaves them
        f[0, 0] = 0.0  # one pixel invalid everywhere
        f[1, 1] = 0.0 if i < 7 else 0.8  # only three valid samples
    stack = np.stack(frames)
    with np.errstate(all="ignore"), pytest.warns(RuntimeWarning):
        expected = np.nan_to_num(np.nanmedian(np.where(stack > 0, stack, np.nan), axis=0))
    result = median_depth(frames)
    assert result.dtype == np.float32 and result.shape == (30, 40)
    np.testing.assert_allclose(result, expected, rtol=1e-6)
    assert result[0, 0] == 0 and result[1, 1] == pytest.approx(0.8)


def test_median_of_an_odd_and_even_count() -> None:
    frames = [np.full((2, 2), v, np.float32) for v in (1.0, 3.0, 2.0)]
    assert median_depth(frames)[0, 0] == 2.0
    assert median_depth([*frames, np.full((2, 2), 4.0, np.float32)])[0, 0] == 2.5


def test_ring_keeps_the_newest_samples_across_the_wrap() -> None:
    ring = AudioRing(seconds=1.0)
    for start in range(0, 2500, 300):  # 10 Hz "rate", 1 s buffer → 10 frames kept
        block = np.arange(start, start + 300, dtype=np.float32)[:, None] / 10000
        ring.write(block, 10, t_first=start / 10)
    assert ring.available == 10
    np.testing.assert_allclose(ring.last(10)[:, 0] * 10000, np.arange(2690, 2700), rtol=1e-6)
    assert ring.end_time == pytest.approx(270.0)


def test_ring_converts_int16_and_restarts_on_a_format_change() -> None:
    ring = AudioRing(seconds=1.0)
    ring.write(np.full((100, 1), 16384, np.int16), 1000, 0.0)
    assert ring.last(1)[0, 0] == pytest.approx(0.5)
    ring.write(np.zeros((10, 2), np.float32), 1000, 0.1)
    assert ring.channels == 2 and ring.available == 10


@pytest.mark.parametrize("rate", [16000, 22050, 44100, 8000])
def test_window_has_the_rate_and_length_asked_for_and_keeps_the_tone(rate: int) -> None:
    native = 44100
    ring = AudioRing(seconds=5.0)
    t = np.arange(4 * native) / native
    tone = (0.5 * np.sin(2 * np.pi * 440 * t)).astype(np.float32)[:, None]
    for i in range(0, len(tone), 1024):
        ring.write(tone[i:i + 1024], native, i / native)
    window = ring.window(3.0, rate)
    assert window is not None and window.shape == (3 * rate, 1) and window.dtype == np.float32
    spectrum = np.abs(np.fft.rfft(window[:, 0]))
    assert np.fft.rfftfreq(len(window), 1 / rate)[spectrum.argmax()] == pytest.approx(440, abs=1)
    assert np.abs(window).max() == pytest.approx(0.5, abs=0.02)
    assert ring.window(4.5, rate) is None  # only 4 s buffered


def test_extrinsics_are_stored_atomically_and_read_back(tmp_path: Path) -> None:
    store = ExtrinsicsStore(tmp_path / "calib")
    assert store.load("table") is None
    transform = Transform(parent="base", child="camera_table", residual_translation_mm=1.2)
    store.save("table", transform)
    store.save("table", transform)  # overwriting leaves one file and no temporaries
    assert [p.name for p in (tmp_path / "calib").iterdir()] == ["camera_table_extrinsics.json"]
    assert json.loads(store.path("table").read_text())["residual_translation_mm"] == 1.2
    assert ExtrinsicsStore(tmp_path / "calib").load("table") == transform
    store.path("table").write_text("{not json")
    assert store.load("table") is None  # a damaged file is reported and ignored, not fatal


def test_only_rigid_transforms_are_accepted() -> None:
    check_rigid(Transform(parent="base", child="cam"))
    flipped = np.diag([1.0, 1.0, -1.0, 1.0]).tolist()
    with pytest.raises(BadRequest, match="determinant"):
        check_rigid(Transform(parent="base", child="cam", matrix=flipped))
    sheared = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]
    with pytest.raises(BadRequest, match="last row"):
        check_rigid(Transform(parent="base", child="cam", matrix=sheared))
    with pytest.raises(BadRequest, match="4×4"):
        check_rigid(Transform(parent="base", child="cam", matrix=[[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]))
