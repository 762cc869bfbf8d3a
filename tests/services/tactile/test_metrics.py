"""TactEx's contact metrics reproduce the values the TactEx rig recorded, and behave on synthetic frames."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from scipy.ndimage import uniform_filter

from services.tactile.metrics import detect_markers, is_contact, marker_displacement, ssim_volume, to_gray

DATA = Path(__file__).resolve().parents[3].parent / "shared" / "data" / "tactex_gelsight_samples"
needs_data = pytest.mark.skipif(not (DATA / "Data_Overview.csv").is_file(),
                                reason=f"real TactEx samples not present at {DATA}")


def _rgb(path: Path) -> np.ndarray:
    return cv2.cvtColor(cv2.imread(str(path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def _recorded_rows() -> list[dict[str, str]]:
    if not (DATA / "Data_Overview.csv").is_file():
        return []
    with open(DATA / "Data_Overview.csv", newline="") as f:
        return [r for r in csv.DictReader(f) if r["SSIM"] != "Reference"]


def _row_id(row: dict[str, str]) -> str:
    return f"{row['Object']}_{row['Hardness_Level']}_C{row['Contact']}"


@needs_data
def test_all_24_contact_rows_are_present() -> None:
    assert len(_recorded_rows()) == 24


@needs_data
@pytest.mark.parametrize("row", _recorded_rows(), ids=_row_id)
def test_reproduces_recorded_ssim_and_displacement(row: dict[str, str]) -> None:
    key = f"{row['Object']}_{row['Hardness_Level']}"
    ref = _rgb(DATA / f"{key}_Ref_0.png")
    frame = _rgb(DATA / f"{key}_Contact{row['Contact']}_0.png")
    assert ssim_volume(ref, frame) == pytest.approx(float(row["SSIM"]), abs=1e-12)
    disp = marker_displacement(detect_markers(ref), detect_markers(frame))
    assert disp == pytest.approx(float(row["Marker_Displacement"]), abs=1e-12)
    assert is_contact(ssim_volume(ref, frame), disp)


@needs_data
def test_gray_matches_imread_grayscale() -> None:
    path = DATA / "lime_0_Contact8_0.png"
    np.testing.assert_array_equal(to_gray(_rgb(path)), cv2.imread(str(path), cv2.IMREAD_GRAYSCALE))


@needs_data
def test_finds_the_9x7_grid_on_real_references() -> None:
    for ref in sorted(DATA.glob("*_Ref_0.png")):
        markers = detect_markers(_rgb(ref))
        assert markers.shape == (63, 2) and markers.dtype == np.int64


def _skimage_style_ssim(a: np.ndarray, b: np.ndarray) -> float:
    """structural_similarity(a, b, win_size=3) on the 3-D volume, written out with scipy."""
    x, y = a.astype(np.float64), b.astype(np.float64)
    ux, uy = uniform_filter(x, 3), uniform_filter(y, 3)
    uxx, uyy, uxy = uniform_filter(x * x, 3), uniform_filter(y * y, 3), uniform_filter(x * y, 3)
    cov = 27.0 / 26.0
    vx, vy, vxy = cov * (uxx - ux * ux), cov * (uyy - uy * uy), cov * (uxy - ux * uy)
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    s = ((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux**2 + uy**2 + c1) * (vx + vy + c2))
    return float(s[1:-1, 1:-1, 1:-1].mean())


def test_ssim_matches_the_volume_definition_on_random_frames() -> None:
    rng = np.random.default_rng(0)
    a = rng.integers(0, 256, (67, 90, 3), dtype=np.uint8)
    b = np.clip(a.astype(int) + rng.integers(-30, 31, a.shape), 0, 255).astype(np.uint8)
    assert ssim_volume(a, b) == pytest.approx(_skimage_style_ssim(a, b), abs=1e-12)
    assert ssim_volume(a, a) == pytest.approx(1.0, abs=1e-15)
    assert ssim_volume(a, b) == pytest.approx(ssim_volume(a[..., ::-1], b[..., ::-1]), abs=1e-15)


def test_ssim_rejects_mismatched_frames() -> None:
    with pytest.raises(ValueError):
        ssim_volume(np.zeros((8, 8, 3), np.uint8), np.zeros((8, 9, 3), np.uint8))


def _dots(centres: list[tuple[float, float]], size: int = 512) -> np.ndarray:
    image = np.full((size, size, 3), 120, np.uint8)
    for x, y in centres:
        cv2.circle(image, (round(x), round(y)), 6, (10, 10, 10), -1)
    return image


def test_displacement_is_the_mean_matched_distance() -> None:
    grid = [(120.0 + 36 * i, 120.0 + 45 * j) for i in range(7) for j in range(6)]
    ref = detect_markers(_dots(grid))
    assert len(ref) == len(grid)
    moved = detect_markers(_dots([(x + 3, y + 4) for x, y in grid]))
    assert marker_displacement(ref, moved) == pytest.approx(5.0)
    assert marker_displacement(ref, ref) == 0.0


def test_far_markers_are_not_matched() -> None:
    ref = np.array([[100, 100], [200, 200]])
    cur = np.array([[103, 104], [300, 300]])  # the second moved more than 40 px: dropped
    assert marker_displacement(ref, cur) == pytest.approx(5.0)
    assert math.isnan(marker_displacement(ref, np.empty((0, 2))))


def test_blobs_near_the_border_are_ignored() -> None:
    assert len(detect_markers(_dots([(40.0, 256.0), (256.0, 480.0)]))) == 0
