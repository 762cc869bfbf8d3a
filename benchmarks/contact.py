"""Contact-metrics benchmark: the platform's vectorised SSIM + markers vs the original code path.

    python -m benchmarks.contact        # writes docs/results/contact.md and contact.json

"original" re-creates what the TactEx code ran per frame pair: scikit-image's structural_similarity
on the H×W×3 frame as one volume (win_size 3; the per-channel flag its version ignored), and marker
detection with per-blob Python loops and a Python-built distance matrix for the Hungarian matching.
Both are timed on the real 512×512 GelSight frames.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
from scipy.optimize import linear_sum_assignment
from skimage.metrics import structural_similarity

from benchmarks.timing import timed_ms
from services.core import reports as results
from services.tactile.contact import measure
from services.tactile.metrics import detect_markers

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "tactex_gelsight_samples"
TARGET_MS, TARGET_SPEEDUP = 10.0, 10.0


def _rgb(path: Path) -> np.ndarray:
    return cv2.cvtColor(cv2.imread(str(path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def original_markers(gray: np.ndarray) -> list[tuple[int, int]]:
    """Per-blob loops, as the original: filter, merge a blob within 20 px into the kept ones, cap at 63."""
    _, mask = cv2.threshold(gray, 40, 255, cv2.THRESH_BINARY_INV)
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    count, _, stats, centroids = cv2.connectedComponentsWithStats(mask)
    h, w = gray.shape
    found: list[list[float]] = []
    for i in range(1, count):
        x, y, _, _, area = stats[i]
        if not (10 < area < 750 and 75 < x < w - 75 and 75 < y < h - 75):
            continue
        cx, cy = int(centroids[i][0]), int(centroids[i][1])
        merged = False
        for kept in found:
            if math.hypot(kept[0] - cx, kept[1] - cy) < 20:
                kept[0], kept[1] = (kept[0] + cx) / 2, (kept[1] + cy) / 2
                merged = True
        if not merged and len(found) < 63:
            found.append([cx, cy])
    return [(int(x), int(y)) for x, y in found]


def original_displacement(ref: list[tuple[int, int]], cur: list[tuple[int, int]]) -> float:
    cost = np.zeros((len(ref), len(cur)))
    for i, (rx, ry) in enumerate(ref):
        for j, (cx, cy) in enumerate(cur):
            d = math.hypot(rx - cx, ry - cy)
            cost[i, j] = d if d <= 40 else 100
    rows, cols = linear_sum_assignment(cost)
    matched = [cost[r, c] for r, c in zip(rows, cols, strict=True) if cost[r, c] < 40]
    return float(np.mean(matched)) if matched else float("nan")


def original_pair(ref: np.ndarray, frame: np.ndarray, ref_gray: np.ndarray, gray: np.ndarray) -> tuple[float, float]:
    ssim = structural_similarity(ref, frame, win_size=3, data_range=255)  # the whole H×W×3 volume
    return ssim, original_displacement(original_markers(ref_gray), original_markers(gray))


def main() -> int:
    ref_path, frame_path = DATA / "banana_0_Ref_0.png", DATA / "banana_0_Contact5_0.png"
    ref, frame = _rgb(ref_path), _rgb(frame_path)
    # The original read grayscale frames from their PNGs (libpng's conversion); so does this path.
    ref_gray, gray = (cv2.imread(str(p), cv2.IMREAD_GRAYSCALE) for p in (ref_path, frame_path))
    ref_markers = detect_markers(ref)
    new = measure(ref, frame)
    old = original_pair(ref, frame, ref_gray, gray)
    contact_ms = timed_ms(lambda: measure(ref, frame), 30)  # reference markers found anew each time
    cached_ms = timed_ms(lambda: measure(ref, frame, ref_markers), 30)  # as the service runs it
    original_ms = timed_ms(lambda: original_pair(ref, frame, ref_gray, gray), 5)
    speedup = original_ms / contact_ms
    figures = {"contact_ms": round(contact_ms, 2), "contact_cached_reference_ms": round(cached_ms, 2),
               "original_ms": round(original_ms, 1), "speedup": round(speedup, 1),
               "same_ssim": bool(abs(new.ssim - old[0]) < 1e-9),
               "same_displacement": bool(abs(new.marker_displacement_px - old[1]) < 1e-9),
               "passed": {"contact_ms": bool(contact_ms <= TARGET_MS), "speedup": bool(speedup >= TARGET_SPEEDUP)}}
    rows = [("metric", "measured", "target", "result"),
            ("contact metrics per 512x512 pair (ms)", f"{contact_ms:.2f}", f"<= {TARGET_MS:g}",
             "PASS" if figures["passed"]["contact_ms"] else "FAIL"),
            ("  with the reference's markers cached (ms)", f"{cached_ms:.2f}", "", "info"),
            ("original code path (ms)", f"{original_ms:.1f}", "~125 here", "info"),
            ("speed-up", f"{speedup:.1f}x", f">= {TARGET_SPEEDUP:g}x",
             "PASS" if figures["passed"]["speedup"] else "FAIL"),
            ("same SSIM / displacement as the original", f"{figures['same_ssim']} / {figures['same_displacement']}",
             "True / True", "")]
    print(results.format_table(rows))
    results.save("contact", rows, figures, "frames: banana_0 reference and contact 5 of the real TactEx samples")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
