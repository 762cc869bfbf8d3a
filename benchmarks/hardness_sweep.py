"""The hardness model across the Shore 00 range on the rig's reference shapes, pressed through the arm.

    python -m benchmarks.hardness_sweep [--model DIR] [--shore 20 35 50 65 80 85 90 95] [--presses 2]
    # writes docs/results/hardness_sweep.md and .json

The arm fine-tuning set (hardness-arm) holds cubes, spheres and cylinders at Shore 00 20–95 since generator
1.7.0 (20–80 before), as produce in the scenarios reaches 95. Each press here is one of hardness-arm's own
(placed anywhere in the workspace, random yaw, aimed at the highest band off by N(0, 2 mm)), planned from a
dataset seed no training set used, with its Shore 00 set to the sweep's value; read as the tactile service reads it.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import statistics
from dataclasses import replace
from pathlib import Path

import numpy as np

from services.core import reports
from services.tactile.datasets import generators
from services.tactile.hardness.predictor import HardnessPredictor
from sim_rig.objects.catalogue import REFERENCE_SHAPES

GENERATOR = "hardness-arm"
SWEEP_SEED = 90_001  # not a seed any shipped dataset was generated with (their default is 0)


def sweep_specs(shores: list[float], presses: int, seed: int = SWEEP_SEED) -> list[generators.PressSpec]:
    """hardness-arm's reference-shape presses in plan order, `presses` per (kind, Shore 00), Shore 00 set."""
    generator = generators.get(GENERATOR)
    wanted = {(kind, shore): presses for kind in REFERENCE_SHAPES for shore in shores}
    specs, index = [], 0
    while any(wanted.values()):
        spec = generator.plan(index, seed)
        index += 1
        if spec.kind not in REFERENCE_SHAPES:
            continue
        shore = next((s for s in shores if wanted[(spec.kind, s)]), None)
        if shore is None:
            continue
        wanted[(spec.kind, shore)] -= 1
        specs.append(replace(spec, shore00=shore, params={**spec.params, "shore00": shore}))
    return specs


def _press(spec: generators.PressSpec) -> tuple[np.ndarray, np.ndarray]:
    got = generators.get(GENERATOR).render(spec)
    return got.reference, np.stack(got.frames)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", type=Path, default=None, help="model folder (default: the shipped model)")
    parser.add_argument("--shore", type=float, nargs="+", default=[20, 35, 50, 65, 80, 85, 90, 95])
    parser.add_argument("--presses", type=int, default=2, help="presses per shape and Shore 00")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    specs = sweep_specs(args.shore, args.presses)
    with mp.get_context("spawn").Pool(args.workers) as pool:
        pressed = pool.map(_press, specs)
    model = HardnessPredictor.default(None) if args.model is None else HardnessPredictor.load(args.model)
    read: dict[tuple[str, float], list[float]] = {}
    for spec, (reference, frames) in zip(specs, pressed, strict=True):
        value, _ = model.predict(reference, frames, samples=1)
        read.setdefault((spec.kind, spec.shore00), []).append(round(value, 2))
    kinds = sorted({k for k, _ in read})
    rows = [("true Shore 00", *(f"{k} read" for k in kinds), "mean error", "RMSE")]
    figures: dict = {"model_id": model.model_id, "presses_per_cell": args.presses, "read": {}, "by_shore": {}}
    for shore in args.shore:
        errors = [v - shore for k in kinds for v in read[(k, shore)]]
        mean_error, rmse = statistics.mean(errors), float(np.sqrt(np.mean(np.square(errors))))
        rows.append((f"{shore:g}", *(" / ".join(f"{v:.1f}" for v in read[(k, shore)]) for k in kinds),
                     f"{mean_error:+.2f}", f"{rmse:.2f}"))
        figures["by_shore"][f"{shore:g}"] = {"mean_error": round(mean_error, 2), "rmse": round(rmse, 2)}
        for k in kinds:
            figures["read"].setdefault(k, {})[f"{shore:g}"] = read[(k, shore)]
    print(reports.format_table(rows))
    notes = (f"Model `{model.model_id}`; {args.presses} presses per shape and Shore 00, each one of {GENERATOR}'s "
             f"reference-shape presses (seed {SWEEP_SEED}) with its Shore 00 set to the row's; readings with dropout "
             "off and the model's mirror rule, as the tactile service gives them. hardness-arm holds these shapes at "
             "Shore 00 20–95 from generator 1.7.0 on (20–80 before).")
    reports.save("hardness_sweep", rows, figures, notes)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
