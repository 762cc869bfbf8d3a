"""`tactex train mulsa ...`: fit a MULSA policy (or one of its baselines/ablations) on demonstrations."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

DATASETS = Path("var") / "datasets"
MODELS = Path("var") / "models"


def train(
    task: Annotated[str, typer.Option("--task", help="packing or pouring")],
    model: Annotated[str, typer.Option("--model", help="registered model name (mulsa, concat, lstm, v_ft, ...)")]
    = "mulsa",
    data: Annotated[Path | None, typer.Option("--data", help="dataset folder (default var/datasets/mulsa-<task>)")]
    = None,
    epochs: Annotated[int, typer.Option("--epochs", min=1)] = 20,
    out: Annotated[Path | None, typer.Option("--out", help="model folder (default var/models/mulsa-<task>-<model>)")]
    = None,
    profile: Annotated[str, typer.Option("--profile", help="cpu (shipped default), cpu_keypoints (cpu with a "
                                         "keypoint head) or paper (ResNet-18, GPU)")] = "cpu",
    seed: Annotated[int, typer.Option("--seed")] = 0,
    batch_size: Annotated[int, typer.Option("--batch-size", min=2)] = 32,
    lr: Annotated[float, typer.Option("--lr")] = 1e-4,
    samples_per_epoch: Annotated[int, typer.Option("--samples-per-epoch", min=0,
                                                   help="balanced draws per epoch (0: the training set's size)")]
    = 6400,
    max_steps: Annotated[int | None, typer.Option("--max-steps", min=1, help="cap on steps per epoch")] = None,
    bf16: Annotated[bool, typer.Option("--bf16/--no-bf16", help="bf16 autocast on CPU")] = False,
    threads: Annotated[int, typer.Option("--threads", min=1)] = 2,
) -> None:
    """Train MODEL for TASK; the best epoch by validation accuracy is saved with its card."""
    import torch

    from services.mulsa.policy.registry import MODELS as REGISTERED
    from services.mulsa.policy.registry import PROFILES
    from services.mulsa.policy.runs import dataset_reader, train_run
    from services.mulsa.policy.train import TrainSettings

    if task not in ("packing", "pouring"):
        raise typer.BadParameter(f"--task must be packing or pouring, got {task!r}")
    if model not in REGISTERED:
        raise typer.BadParameter(f"unknown model {model!r}; known: {', '.join(REGISTERED)}")
    if profile not in PROFILES:
        raise typer.BadParameter(f"unknown profile {profile!r}; known: {', '.join(PROFILES)}")
    data = data or DATASETS / f"mulsa-{task}"
    out = out or MODELS / (f"mulsa-{task}-{model}" + ("" if profile == "cpu" else f"-{profile}"))
    torch.set_num_threads(threads)
    command = " ".join(["tactex", *sys.argv[1:]]) if Path(sys.argv[0]).name == "tactex" else \
        (f"tactex train mulsa --task {task} --model {model} --data {data} --epochs {epochs} --out {out} "
         f"--profile {profile} --seed {seed} --samples-per-epoch {samples_per_epoch}")
    settings = TrainSettings(epochs=epochs, batch_size=batch_size, lr=lr, seed=seed, max_steps=max_steps, bf16=bf16,
                             samples_per_epoch=samples_per_epoch or None)
    try:
        read = dataset_reader(data)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise typer.Exit(1) from None
    metrics = train_run(task, model, read, out, profile=profile, settings=settings, command=command, data=data,
                        log=lambda line: print(line, file=sys.stderr))
    print(json.dumps({"out": str(out), **{k: v for k, v in metrics.items() if k != "history"}}))


def evaluate(
    task: Annotated[str, typer.Option("--task", help="packing or pouring")],
    model_dirs: Annotated[list[Path], typer.Option("--model-dir", help="policy checkpoint folder; repeat for several")],
    episodes: Annotated[int, typer.Option("--episodes", min=1, help="closed-loop episodes per base / start weight")]
    = 20,
    variants: Annotated[list[str] | None, typer.Option("--variant", help="default: the 4 bases / 60, 110, 120 g")]
    = None,
    max_steps: Annotated[int, typer.Option("--max-steps", min=1)] = 200,
    timeout: Annotated[float, typer.Option("--timeout", help="wall seconds per episode")] = 600.0,
    workdir: Annotated[Path, typer.Option("--workdir", help="stack folders and per-episode records")]
    = Path("var/eval/mulsa"),
    prior_correction: Annotated[float, typer.Option("--prior-correction", min=0.0, max=2.0,
                                                    help="weight of the training prior added to the logits "
                                                         "(1 undoes class-balanced sampling; its own table row)")]
    = 0.0,
    row: Annotated[str | None, typer.Option("--row", help="table row name (default: the model's name, with "
                                                          "-<profile>, -arm<s>, -prior<w>, -ens<n> where they apply)")]
    = None,
    ensemble: Annotated[list[Path] | None, typer.Option("--ensemble", help="another checkpoint deciding with "
                                                                           "--model-dir (mean of the class "
                                                                           "probabilities); repeat for several")]
    = None,
    seed_base: Annotated[int | None, typer.Option("--seed-base", min=0, help="episode i runs seed BASE + i "
                                                                             "(default: the evaluation seeds, 100000; "
                                                                             "another base repeats a row on fresh "
                                                                             "episodes)")]
    = None,
) -> None:
    """Run each policy closed loop through the services (task rig, sensors, arm, mulsa) and write
    docs/results/mulsa_<task>.md, mulsa.json and attention plots."""
    import asyncio

    from services.mulsa import evaluation

    if task not in ("packing", "pouring"):
        raise typer.BadParameter(f"--task must be packing or pouring, got {task!r}")
    chosen = tuple(variants) if variants else evaluation.default_variants(task)
    if row is not None and len(model_dirs) > 1:
        raise typer.BadParameter("--row names one row: give one --model-dir with it")
    if ensemble and len(model_dirs) > 1:
        raise typer.BadParameter("--ensemble joins one policy: give one --model-dir with it")
    for model_dir in model_dirs:
        runs = asyncio.run(evaluation.evaluate_model(model_dir, task, chosen, episodes, workdir, max_steps, timeout,
                                                           prior_correction=prior_correction, row=row,
                                                           ensemble=tuple(ensemble or ()),
                                                           seed_base=evaluation.SEED_BASE if seed_base is None
                                                           else seed_base))
        name = runs[0].model if runs else model_dir.name
        figures = evaluation.write_report(task, name, runs, workdir / "episodes")
        print(json.dumps({"model": name, **{k: v for k, v in figures.items() if k != "attention_mean"}}))
