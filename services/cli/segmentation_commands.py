"""`tactex train segmentation` and `tactex eval segmentation`: the rig-trained dense segmenter."""

from __future__ import annotations

import json
import logging
import os
import sys
from pathlib import Path
from typing import Annotated

import typer

DATA = Path("var/segmentation/train")


def _command(default: str) -> str:
    return " ".join(["tactex", *sys.argv[1:]]) if Path(sys.argv[0]).name == "tactex" else default


def train(
    data: Annotated[Path, typer.Option("--data", help="render folder (missing scenes are rendered first)")] = DATA,
    scenes: Annotated[int, typer.Option("--scenes", min=2, help="generated scenes of 1–6 objects")] = 480,
    out: Annotated[Path | None, typer.Option("--out", help="model folder (default: the shipped one)")] = None,
    steps: Annotated[int | None, typer.Option("--steps", min=1)] = None,
    seed: Annotated[int, typer.Option("--seed", help="training seed (the render seed is --data-seed)")] = 0,
    data_seed: Annotated[int, typer.Option("--data-seed")] = 0,
    workers: Annotated[int, typer.Option("--workers", min=1, help="render processes")] = 1,
    threads: Annotated[int, typer.Option("--threads", min=1, help="torch CPU threads")] = 1,
    init: Annotated[Path | None, typer.Option("--init", help="model folder to continue from")] = None,
    crop: Annotated[int | None, typer.Option("--crop", min=32, help="crop side, a multiple of 32")] = None,
    batch: Annotated[int | None, typer.Option("--batch", min=1)] = None,
    lr: Annotated[float | None, typer.Option("--lr")] = None,
    object_crop_p: Annotated[float | None, typer.Option("--object-crop-p", min=0, max=1)] = None,
    background_weight: Annotated[float | None, typer.Option("--background-weight", min=0)] = None,
    depth: Annotated[bool, typer.Option("--depth/--no-depth", help="RGB-D input (renders with depth); from an RGB "
                                        "--init model it starts as that model")] = False,
) -> None:
    """Render rig scenes with exact masks (resumable) and train the dense segmenter on them (seeded)."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco
    from dataclasses import replace

    from services.segmentation.dataset import generate_dataset
    from services.segmentation.store import DEFAULT_MODEL_ID, MODELS_DIR
    from services.segmentation.training import TrainConfig
    from services.segmentation.training import train as run

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    command = _command(f"tactex train segmentation --data {data} --scenes {scenes} --seed {seed}")
    data_card = generate_dataset(data, scenes, seed=data_seed, workers=workers, command=command)
    given = {"steps": steps, "crop": crop, "batch": batch, "lr": lr, "object_crop_p": object_crop_p,
             "background_weight": background_weight}
    config = replace(TrainConfig(seed=seed, threads=threads, depth=depth),
                     **{k: v for k, v in given.items() if v is not None})
    folder = out or MODELS_DIR / DEFAULT_MODEL_ID
    card = run(data, folder, config, command=command, data_card=data_card, init=init)
    _fit_shape(data, folder, command)
    print(json.dumps({"out": str(folder), **card["validation"],
                      "seconds": card["train"]["seconds"]}))


def _fit_shape(data: Path, folder: Path, command: str) -> dict:
    from services.segmentation.shape_fit import fit_shape_prior
    from services.segmentation.store import update_card

    summary = {**fit_shape_prior(data, folder), "command": command}
    update_card(folder, shape_prior=summary)
    return summary


def train_shape(
    data: Annotated[Path, typer.Option("--data", help="render folder (missing scenes are rendered first)")] = DATA,
    scenes: Annotated[int, typer.Option("--scenes", min=1, help="generated scenes of 1–6 objects")] = 480,
    model: Annotated[Path | None, typer.Option("--model", help="model folder (default: the shipped one)")] = None,
    data_seed: Annotated[int, typer.Option("--data-seed")] = 0,
    workers: Annotated[int, typer.Option("--workers", min=1, help="render processes")] = 1,
) -> None:
    """Fit a model folder's shape prior (shape_prior.json: per-kind visible size) on rig renders with exact
    masks; `train segmentation` does this after training."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    from services.segmentation.dataset import generate_dataset
    from services.segmentation.store import DEFAULT_MODEL_ID, MODELS_DIR

    command = _command(f"tactex train segmentation-shape --data {data} --scenes {scenes}")
    generate_dataset(data, scenes, seed=data_seed, workers=workers, command=command)
    summary = _fit_shape(data, model or MODELS_DIR / DEFAULT_MODEL_ID, command)
    print(json.dumps(summary["objects"]))


def evaluate(
    backends: Annotated[str, typer.Option("--backend", help="comma list: dense, oracle, package.module:Class")]
    = "dense,oracle",
    model: Annotated[Path | None, typer.Option("--model", help="model folder of the dense backend")] = None,
    scenes: Annotated[int, typer.Option("--scenes", min=1, help="held-out generated scenes of 1–6 objects")] = 60,
    seed: Annotated[int, typer.Option("--seed", help="held-out scene seed (never a training seed)")] = 9,
    update_card: Annotated[bool, typer.Option("--update-card/--no-update-card",
                                              help="store the metrics in the model's card.json")] = False,
    write: Annotated[bool, typer.Option("--write/--no-write", help="write docs/results/segmentation.*")] = True,
) -> None:
    """Held-out scenes: mean IoU, centroid error, success per kind, ms per frame; table + last-line JSON."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco
    from services.segmentation.evaluation import EvalConfig, report, run_evaluation

    names = tuple(b.strip() for b in backends.split(",") if b.strip())
    report(run_evaluation(EvalConfig(backends=names, model_dir=model, scenes=scenes, seed=seed)), write=write,
           update_model_card=update_card)
