"""TactEx's contact metrics: SSIM against the reference frame and mean marker displacement.

Both reproduce the values the TactEx rig recorded (``Data_Overview.csv``) exactly, vectorised:

- SSIM is scikit-image's ``structural_similarity`` as the original called it: the H×W×3 frame is one
  3-D volume (its per-channel flag was ignored), uniform 3×3×3 window, data range 255, sample
  covariance, K1 = 0.01, K2 = 0.03, mean over the volume cropped by one voxel on every axis.
- Markers are dark blobs found by an inverse threshold, matched to the reference markers by a
  Hungarian assignment; displacement is the mean matched distance in pixels.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from scipy.optimize import linear_sum_assignment

SSIM_CONTACT_MAX = 0.96  # contact when SSIM <= this ...
DISPLACEMENT_CONTACT_MIN_PX = 2.0  # ... and mean marker displacement >= this

_K1, _K2 = 0.01, 0.03
_WINDOW_VOXELS = 27  # 3×3×3

_MARKER_THRESHOLD = 40
_MARKER_AREA = (10, 750)  # exclusive bounds, px
_BORDER_PX = 75  # the blob's bounding-box corner must lie strictly inside this margin
_MERGE_PX = 20.0
_MAX_MARKERS = 63  # the 9×7 grid; further blobs are dirt, not markers
_MATCH_MAX_PX = 40.0
_UNMATCHABLE_COST = 100.0
_OPEN_KERNEL = np.ones((3, 3), np.uint8)
_ONES_1X3 = np.ones((1, 3), np.float32)
_SSIM_STRIP_ROWS = 32
# libpng's RGB→gray weights (Q15) for OpenCV's (0.299, 0.587) request; truncated, not rounded
_GRAY_Q15 = np.array([[9797.0, 19234.0, 3737.0]], np.float32)


def _window_sums(a: np.ndarray) -> np.ndarray:
    """3×3×3 window sums of an h×W×3 float32 block of integers, interior only, as float64.

    The sums stay below 2**24, so float32 is exact and the cv2 kernels are fast.
    """
    s = cv2.boxFilter(cv2.transform(a, _ONES_1X3), -1, (3, 3), normalize=False, borderType=cv2.BORDER_REFLECT)
    return s[1:-1, 1:-1].astype(np.float64)


def ssim_volume(ref: np.ndarray, frame: np.ndarray, data_range: float = 255.0) -> float:
    """SSIM of two H×W×3 uint8 frames treated as one 3-D volume with a 3×3×3 uniform window.

    After cropping one voxel on every axis only the middle channel's windows remain, and each of
    them spans all three channels: the local statistics are 3×3 box sums of per-pixel channel sums.
    The result does not depend on the channel order (RGB or BGR).
    """
    if ref.shape != frame.shape:
        raise ValueError(f"frames differ in shape: {ref.shape} vs {frame.shape}")
    if ref.ndim != 3 or ref.shape[2] != 3 or min(ref.shape[:2]) < 3:
        raise ValueError(f"expected H×W×3 frames of at least 3×3 pixels, got {ref.shape}")
    n = float(_WINDOW_VOXELS)
    cov_norm = n / (n - 1.0)  # sample covariance, as use_sample_covariance=True
    c1 = (_K1 * data_range) ** 2
    c2 = (_K2 * data_range) ** 2
    h, w = ref.shape[:2]
    total = 0.0
    # Strips of rows keep the float64 temporaries small: whole-frame temporaries cost more in
    # page faults (fresh mmap'd memory per call) than in arithmetic.
    for r0 in range(1, h - 1, _SSIM_STRIP_ROWS):
        r1 = min(r0 + _SSIM_STRIP_ROWS, h - 1)
        x = ref[r0 - 1 : r1 + 1].astype(np.float32)
        y = frame[r0 - 1 : r1 + 1].astype(np.float32)
        ux, uy = _window_sums(x) / n, _window_sums(y) / n
        vx = cov_norm * (_window_sums(x * x) / n - ux * ux)
        vy = cov_norm * (_window_sums(y * y) / n - uy * uy)
        vxy = cov_norm * (_window_sums(x * y) / n - ux * uy)
        s = ((2.0 * ux * uy + c1) * (2.0 * vxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2))
        total += float(s.sum(dtype=np.float64))
    return total / ((h - 2) * (w - 2))


def to_gray(image: np.ndarray) -> np.ndarray:
    """Grayscale as ``cv2.imread(png, IMREAD_GRAYSCALE)`` gives it (libpng's fixed-point weights).

    The recorded displacements were computed on frames read that way; ``cv2.cvtColor`` rounds
    differently and flips ~500 pixels per frame across the marker threshold.
    """
    if image.ndim == 2:
        return image.astype(np.uint8, copy=False)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"expected an H×W or H×W×3 RGB image, got {image.shape}")
    # the weighted sums are integers below 2**24: exact in float32
    q15 = cv2.transform(image.astype(np.float32), _GRAY_Q15)
    return np.floor(q15 * (1.0 / 32768.0)).astype(np.uint8)


def _merge_close(candidates: np.ndarray) -> np.ndarray:
    """TactEx's sequential merge: a blob within 20 px of kept markers is averaged into each of them.

    Rarely needed (two blobs of one marker); kept exact because the recorded figures depend on it.
    Squared distances are exact here (integers and their halves), so ``< 400`` equals ``norm < 20``.
    """
    kept = np.empty((len(candidates), 2), np.float64)
    n = 0
    for c in candidates.astype(np.float64):
        near = ((kept[:n] - c) ** 2).sum(axis=1) < _MERGE_PX**2
        if near.any():
            kept[:n][near] = (kept[:n][near] + c) / 2.0
        elif n != _MAX_MARKERS:
            kept[n] = c
            n += 1
    return kept[:n].astype(np.int64)


def detect_markers(image: np.ndarray) -> np.ndarray:
    """Marker centroids (N×2 int64, x then y, N ≤ 63) of an RGB or grayscale GelSight frame."""
    gray = to_gray(image)
    _, binary = cv2.threshold(gray, _MARKER_THRESHOLD, 255, cv2.THRESH_BINARY_INV)
    cleaned = cv2.morphologyEx(binary, cv2.MORPH_OPEN, _OPEN_KERNEL, iterations=1)
    _, _, stats, centroids = cv2.connectedComponentsWithStats(cleaned, connectivity=8)
    stats, centroids = stats[1:], centroids[1:]  # label 0 is the background
    h, w = gray.shape
    left, top, area = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP], stats[:, cv2.CC_STAT_AREA]
    keep = (
        (area > _MARKER_AREA[0]) & (area < _MARKER_AREA[1])
        & (left > _BORDER_PX) & (left < w - _BORDER_PX)
        & (top > _BORDER_PX) & (top < h - _BORDER_PX)
    )
    candidates = centroids[keep].astype(np.int64)  # truncation, as int() on positive floats
    if len(candidates) > 1:
        d2 = ((candidates[:, None, :] - candidates[None, :, :]) ** 2).sum(axis=2)
        np.fill_diagonal(d2, np.iinfo(np.int64).max)
        if d2.min() < _MERGE_PX**2:
            return _merge_close(candidates)
    return candidates[:_MAX_MARKERS]


def marker_displacement(ref_markers: np.ndarray, markers: np.ndarray) -> float:
    """Mean distance (px) of markers matched one-to-one to the reference markers; NaN if none match.

    Hungarian assignment on Euclidean distances with pairs over 40 px priced at 100, then matches of
    40 px or more dropped.
    """
    ref = np.asarray(ref_markers, dtype=np.float64).reshape(-1, 2)
    cur = np.asarray(markers, dtype=np.float64).reshape(-1, 2)
    if len(ref) == 0 or len(cur) == 0:
        return math.nan
    dist = np.sqrt(((cur[:, None, :] - ref[None, :, :]) ** 2).sum(axis=2))
    cost = np.where(dist > _MATCH_MAX_PX, _UNMATCHABLE_COST, dist)
    rows, cols = linear_sum_assignment(cost)
    matched = cost[rows, cols]
    matched = matched[matched < _MATCH_MAX_PX]
    if len(matched) == 0:
        return math.nan
    return float(np.mean(matched))


def is_contact(ssim: float, displacement_px: float) -> bool:
    """TactEx's contact rule (both cues, so neither lighting flicker nor drift alone triggers it)."""
    return ssim <= SSIM_CONTACT_MAX and displacement_px >= DISPLACEMENT_CONTACT_MIN_PX
