"""How hardness models read TactEx's 7 objects (setup B, `hardness-finetune`), object by object.

    python -m benchmarks.hardness_objects MODEL_DIR [MODEL_DIR ...] [--data DATASET_DIR]

Leave-one-object-out asks a model to place an object it never saw among six it did. This asks the
easier question first: per object, the median and spread of a checkpoint's readings on all 40 presses,
whether or not it trained on them (each model's card says what it saw). A model that cannot separate
the five cubes (Shore 00 66–80) in its own training presses will not separate them held out either.
Prints the table; last line one JSON object; docs/results/hardness_objects.md and .json.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from services.core import reports
from services.tactile.hardness.evaluation import on_split

DEFAULT_DATA = Path("var") / "datasets" / "hardness-finetune"
CUBES = (66.0, 80.0)  # the five rubber cubes' Shore 00 band


def per_object(pred: np.ndarray, true: np.ndarray) -> dict[str, dict[str, float]]:
    """Shore 00 truth → median and standard deviation of the readings of that object's presses."""
    readings = {t: pred[true == t] for t in sorted(set(true.tolist()))}
    return {f"{t:g}": {"median": round(float(np.median(p)), 2), "sd": round(float(p.std()), 2)}
            for t, p in readings.items()}


def cube_spearman(pred: np.ndarray, true: np.ndarray) -> float:
    """Spearman ρ over the cubes' presses alone: the hard part of the ranking (62 and 88 sit outside the band)."""
    cubes = (true >= CUBES[0]) & (true <= CUBES[1])
    return float(spearmanr(pred[cubes], true[cubes])[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("models", nargs="+", type=Path)
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA)
    args = parser.parse_args()
    figures: dict = {"data": str(args.data), "models": {}}
    header: tuple[str, ...] = ()
    rows: list[tuple[str, ...]] = []
    for model in args.models:
        result = on_split(model, args.data, split=None)
        objects = per_object(result.pred, result.true)
        header = ("model", "RMSE", "ρ", "cubes ρ", *(f"{t} median ± sd" for t in objects))
        entry = {k: round(float(result.figures[k]), 3) for k in ("rmse", "spearman")}
        entry |= {"cube_spearman": round(cube_spearman(result.pred, result.true), 3), "per_object": objects}
        figures["models"][str(model)] = entry
        rows.append((str(model), f"{entry['rmse']:.2f}", f"{entry['spearman']:.3f}", f"{entry['cube_spearman']:.3f}",
                     *(f"{o['median']:.1f} ± {o['sd']:.1f}" for o in objects.values())))
    print(reports.format_table([header, *rows]))
    reports.save("hardness_objects", [header, *rows], figures,
                 "All 40 presses of each object, each read by the model's mirror rule. Columns: the objects' true "
                 "Shore 00. Whether a model trained on these presses is in its card (`data`, `rehearsal`).")
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
