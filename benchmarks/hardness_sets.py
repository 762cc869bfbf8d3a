"""Hardness models side by side on the rig's press sets, without touching docs/results/hardness.*.

    python -m benchmarks.hardness_sets MODEL_DIR [MODEL_DIR ...] [--set LABEL=DATASET_DIR[:SPLIT]] ...

Each model folder is read as `tactex eval hardness` reads it (its mirror rule; presses where the contact
fired). Default sets: hardness-arm test, hardness-arm-1.5.0 test (when on disk) and fruit-ripeness.
Prints RMSE / ρ / n per model and set; last line one JSON object; docs/results/hardness_sets.md and .json.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from services.core import reports
from services.tactile.hardness.evaluation import on_split

DATASETS = Path("var") / "datasets"
DEFAULT_SETS = {"hardness-arm test": (DATASETS / "hardness-arm", "test"),
                "hardness-arm-1.5.0 test": (DATASETS / "hardness-arm-1.5.0", "test"),
                "fruit-ripeness": (DATASETS / "fruit-ripeness", None)}


def parse_set(text: str) -> tuple[str, tuple[Path, str | None]]:
    label, _, where = text.partition("=")
    folder, _, split = where.partition(":")
    return label, (Path(folder), split or None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("models", nargs="+", type=Path)
    parser.add_argument("--set", dest="sets", action="append", default=[], help="LABEL=DATASET_DIR[:SPLIT]")
    args = parser.parse_args()
    sets = dict(parse_set(s) for s in args.sets) if args.sets else DEFAULT_SETS
    sets = {label: where for label, where in sets.items() if (where[0] / "index.csv").is_file()}
    rows: list[tuple[str, ...]] = [("model", *sets)]
    figures: dict = {"sets": {label: {"path": str(p), "split": split} for label, (p, split) in sets.items()},
                     "models": {}}
    for model in args.models:
        scored = {label: on_split(model, folder, split, fired_only=True).figures
                  for label, (folder, split) in sets.items()}
        figures["models"][str(model)] = {label: {k: round(float(f[k]), 3) for k in ("rmse", "spearman")} | {"n": f["n"]}
                                         for label, f in scored.items()}
        rows.append((str(model), *(f"{f['rmse']:.2f} / ρ {f['spearman']:.2f} / {f['n']}" for f in scored.values())))
    print(reports.format_table(rows))
    reports.save("hardness_sets", rows, figures,
                 "RMSE / Spearman ρ / presses, Shore 00, each press read by the model's mirror rule; presses where "
                 "the contact fired. Datasets: `tactex dataset generate` (services/tactile/datasets/README.md).")
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
