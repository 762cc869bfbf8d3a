"""How much a packing policy's cameras see of the peg's offset from the pocket centre.

    python -m benchmarks.mulsa_views            # docs/results/mulsa_views.md + .json

The policy must stop its alignment moves over the pocket centre before it pushes down; a peg that meets
the hard slope off centre needs more back-off steps than the expert's episodes taught (services/mulsa/README.md).
The peg is placed at its start height (5 mm above the rim) over the centre and then offset along x or y;
the figure is the share of the frame whose colour changes by more than 8 levels (summed over RGB), on the
stored 96 × 128 frames and on the CPU profile's 70 × 88 resize. The table camera looks along x.
"""

from __future__ import annotations

import json

import cv2
import numpy as np

from services.core import reports as results
from services.mulsa.policy.registry import make_config
from sim_rig.tasks.packing import PackingTask

OFFSETS_MM = ((1.0, 0.0), (3.0, 0.0), (-3.0, 0.0), (0.0, 1.0), (0.0, -3.0))
CHANGE_LEVELS = 8


def frames(dx_mm: float, dy_mm: float) -> dict[str, np.ndarray]:
    """Table and wrist frames with the peg 5 mm above the rim, offset from the pocket centre."""
    task = PackingTask("hard_slanted", 0)
    try:
        task.start_offset_m, task.start_height_m = (dx_mm * 1e-3, dy_mm * 1e-3), 0.005
        obs = task.reset()
        return {"table": obs.table.astype(np.int32), "wrist": obs.wrist.astype(np.int32)}
    finally:
        task.close()


def changed_share(a: np.ndarray, b: np.ndarray, size: tuple[int, int] | None = None) -> float:
    if size is not None:
        h, w = size
        a, b = (cv2.resize(x.astype(np.uint8), (w, h), interpolation=cv2.INTER_AREA).astype(np.int32) for x in (a, b))
    return float((np.abs(a - b).sum(axis=-1) > CHANGE_LEVELS).mean())


def main() -> int:
    resize = make_config("mulsa", "packing", "cpu").resize
    centre = frames(0.0, 0.0)
    rows = [("peg offset (mm)", "table: changed % (96×128 / 70×88)", "wrist: changed % (96×128 / 70×88)")]
    figures: dict = {"resize": list(resize), "change_levels": CHANGE_LEVELS, "offsets": []}
    for dx, dy in OFFSETS_MM:
        moved = frames(dx, dy)
        entry = {"dx_mm": dx, "dy_mm": dy}
        cells = []
        for camera in ("table", "wrist"):
            full, small = (changed_share(centre[camera], moved[camera], s) for s in (None, resize))
            entry[camera] = {"changed_full": round(full, 4), "changed_resized": round(small, 4)}
            cells.append(f"{100 * full:.2f} / {100 * small:.2f}")
        figures["offsets"].append(entry)
        rows.append((f"x {dx:+.0f}, y {dy:+.0f}", *cells))
    print(results.format_table(rows))
    results.save("mulsa_views", rows, figures,
                 "peg 5 mm above the rim of the hard-slanted base, offset from the pocket centre; share of pixels "
                 f"whose RGB sum changes by more than {CHANGE_LEVELS} levels against the centred peg")
    print(json.dumps({f"{c}_x3_changed": figures["offsets"][1][c]["changed_resized"] for c in ("table", "wrist")}
                     | {f"{c}_y3_changed": figures["offsets"][4][c]["changed_resized"] for c in ("table", "wrist")}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
