"""`tactex dataset ...`: generate the hardness datasets on the simulated rig and show their cards."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer(help="Hardness datasets generated on the simulated rig.", no_args_is_help=True)


@app.command()
def generate(
    name: Annotated[str, typer.Argument(help="hardness-pretrain, hardness-finetune, fruit-ripeness or"
                                        " hardness-unseen-shapes")],
    out: Annotated[Path, typer.Option("--out", help="dataset folder (created; existing presses are kept)")],
    n: Annotated[int | None, typer.Option("--n", min=1, help="presses to plan (default: the full dataset)")] = None,
    workers: Annotated[int, typer.Option("--workers", min=1, help="worker processes")] = 1,
    seed: Annotated[int, typer.Option("--seed", help="dataset seed")] = 0,
) -> None:
    """Generate dataset NAME into --out; resumable: presses already on disk are skipped."""
    from services.tactile.datasets import generate as run
    from services.tactile.datasets.generators import GENERATORS

    if name not in GENERATORS:
        raise typer.BadParameter(f"unknown dataset {name!r}; known: {', '.join(sorted(GENERATORS))}")
    command = " ".join(["tactex", *sys.argv[1:]]) if Path(sys.argv[0]).name == "tactex" else \
        f"tactex dataset generate {name} --out {out} --n {n} --workers {workers} --seed {seed}"
    result = run(name, out, n=n, workers=workers, seed=seed, command=command)
    print(json.dumps({"out": str(result.out), "planned": result.planned, "written": result.written,
                      "skipped": result.skipped, "seconds": round(result.seconds, 2),
                      "mean_press_s": round(result.press_seconds, 3)}))


@app.command()
def info(folder: Annotated[Path, typer.Argument(help="a dataset folder")]) -> None:
    """Print the dataset card (card.json) of FOLDER."""
    card = folder / "card.json"
    if not card.is_file():
        print(f"no card.json in {folder} (generation not finished?)", file=sys.stderr)
        raise typer.Exit(1)
    print(card.read_text(), end="")
