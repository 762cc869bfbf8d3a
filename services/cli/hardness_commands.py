"""`tactex train hardness ...` and `tactex eval hardness ...`: hardness models (TactEx §2.2, §3.1)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

train_app = typer.Typer(help="Train models (hardness; later: segmentation, mulsa).", no_args_is_help=True)
eval_app = typer.Typer(help="Evaluate models and write docs/results/.", no_args_is_help=True)

DATASETS = Path("var") / "datasets"
MODELS = Path("var") / "models"
STAGE_DATA = {"pretrain": "hardness-pretrain", "finetune": "hardness-finetune"}
EVAL_STAGES = ("pretrain", "loo", "loo_arm", "unseen", "fruit", "arm")


@train_app.callback()
def _train() -> None:
    """Train a model."""


@eval_app.callback()
def _eval() -> None:
    """Evaluate a model."""


@train_app.command("hardness")
def train_hardness(
    stage: Annotated[str, typer.Option("--stage", help="pretrain or finetune")],
    arch: Annotated[str | None, typer.Option("--arch", help="architecture name (default: the CPU default)")] = None,
    data: Annotated[list[Path] | None, typer.Option("--data", help="dataset folder (default var/datasets/"
                                                    "hardness-<stage>); finetune: repeat it to train on several")]
    = None,
    init: Annotated[Path | None, typer.Option("--init", help="checkpoint folder to start from (finetune: required)")]
    = None,
    epochs: Annotated[int | None, typer.Option("--epochs", min=1)] = None,
    input_size: Annotated[int | None, typer.Option("--input-size", min=32)] = None,
    frames: Annotated[int | None, typer.Option("--frames", help="2: [C2,C8]−C1; 4: [C2,C4,C6,C8]−C1 (default 2)")]
    = None,
    out: Annotated[Path | None, typer.Option("--out", help="model folder (default var/models/<id>-<stage>)")] = None,
    seed: Annotated[int, typer.Option("--seed")] = 0,
    batch_size: Annotated[int | None, typer.Option("--batch-size", min=2)] = None,
    lr_body: Annotated[float | None, typer.Option("--lr-body", help="backbone + sequence encoder lr")] = None,
    lr_head: Annotated[float | None, typer.Option("--lr-head", help="regression head lr")] = None,
    bf16: Annotated[bool, typer.Option("--bf16/--no-bf16", help="bf16 autocast (faster ResNets on AMX CPUs)")] = False,
    vflip: Annotated[bool, typer.Option("--vflip/--no-vflip", help="also flip vertically")] = False,
    jitter: Annotated[float, typer.Option("--jitter", min=0.0, help="colour jitter: brightness, contrast and saturation"
                                          " factor (hue a tenth of it); TactEx 0.1")] = 0.1,
    limit: Annotated[int | None, typer.Option("--limit", min=2, help="use only the first N training presses")] = None,
    backbone_weights: Annotated[Path | None, typer.Option("--backbone-weights", help="local torchvision state_dict")]
    = None,
    threads: Annotated[int, typer.Option("--threads", min=1, help="torch threads (1 is fastest on a shared CPU)")] = 1,
    rehearsal: Annotated[float | None, typer.Option("--rehearsal", min=0.0, help="finetune: pretraining presses"
                                                    " replayed per fine-tuning press (default: the stage's)")] = None,
) -> None:
    """Pretrain a hardness model, or fine-tune a checkpoint (on the fine-tuning objects, or on the rig's arm
    presses: --data var/datasets/hardness-arm --data var/datasets/hardness-arm-fruit)."""
    from services.tactile.hardness.augment import Augmentation
    from services.tactile.hardness.models import ARCHITECTURES, CPU_DEFAULT
    from services.tactile.hardness.runs import default_config, finetune, model_id, pretrain

    if stage not in STAGE_DATA:
        raise typer.BadParameter(f"--stage must be pretrain or finetune, got {stage!r}")
    if arch is not None and arch not in ARCHITECTURES:
        raise typer.BadParameter(f"unknown architecture {arch!r}; known: {', '.join(sorted(ARCHITECTURES))}")
    if stage == "finetune" and init is None:
        raise typer.BadParameter("--stage finetune needs --init (a pretrained checkpoint folder)")
    if init is not None:  # unless given, continue the checkpoint's architecture and input
        from services.tactile.hardness.checkpoint import read_card

        theirs = read_card(init)
        input_size, frames = input_size or theirs["config"]["input_size"], frames or theirs["config"]["frames"]
        arch = arch or theirs["arch"]
    arch = arch or CPU_DEFAULT
    config = default_config(arch, stage, epochs=epochs, input_size=input_size, frames=frames or 2, seed=seed,
                            batch_size=batch_size, lr_body=lr_body, lr_head=lr_head, bf16=bf16, threads=threads,
                            augmentation=Augmentation(brightness=jitter, contrast=jitter, saturation=jitter,
                                                       hue=jitter / 10, vflip=vflip),
                            rehearsal=rehearsal if stage == "finetune" else None)
    data = data or [DATASETS / STAGE_DATA[stage]]
    out = out or MODELS / f"{model_id(config)}-{stage}"
    if stage == "pretrain":
        if len(data) != 1:
            raise typer.BadParameter("--stage pretrain takes one --data folder")
        result = pretrain(config, data[0], out, init=init, backbone_weights=backbone_weights, limit=limit)
    else:
        result = finetune(config, data, init, out, limit=limit)  # type: ignore[arg-type]
    print(json.dumps({"out": str(out), "best_epoch": result.result.best_epoch, "metrics": result.metrics,
                      "seconds": round(result.result.seconds, 1)}))


@eval_app.command("hardness")
def eval_hardness(
    model: Annotated[Path | None, typer.Option("--model", help="fine-tuned model folder (default: the shipped one)")]
    = None,
    pretrained: Annotated[Path | None, typer.Option("--pretrained", help="its pretrained checkpoint (default:"
                                                   " MODEL/pretrained)")] = None,
    stages: Annotated[str, typer.Option("--stages", help="comma list of pretrain, loo, loo_arm, unseen, fruit, arm")]
    = ",".join(EVAL_STAGES),
    pretrain_data: Annotated[Path, typer.Option("--pretrain-data")] = DATASETS / "hardness-pretrain",
    finetune_data: Annotated[Path, typer.Option("--finetune-data")] = DATASETS / "hardness-finetune",
    unseen_data: Annotated[Path, typer.Option("--unseen-data")] = DATASETS / "hardness-unseen-shapes",
    fruit_data: Annotated[Path, typer.Option("--fruit-data")] = DATASETS / "fruit-ripeness",
    arm_data: Annotated[Path, typer.Option("--arm-data")] = DATASETS / "hardness-arm",
    loo_epochs: Annotated[int | None, typer.Option("--loo-epochs", min=1, help="fine-tuning epochs per fold")] = None,
    loo_arm_data: Annotated[list[Path] | None, typer.Option("--loo-arm-data", help="loo_arm: the presses to fine-tune"
                                                            " on before the folds (default: the model's own last-stage"
                                                            " data); repeat for several")] = None,
    fired_only: Annotated[bool, typer.Option("--fruit-fired-only/--fruit-all", help="fruit: only presses where"
                                            " the contact rule fired")] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots")] = True,
) -> None:
    """Table 2 (pretrain test, leave-one-object-out, unseen shapes) and Table 3 (fruit rank test) for one
    model; results accumulate per model in docs/results/hardness.{md,json}."""
    from services.tactile.hardness.predictor import DEFAULT_MODEL, MODELS_DIR
    from services.tactile.hardness.suite import evaluate_model

    wanted = [s.strip() for s in stages.split(",") if s.strip()]
    unknown = sorted(set(wanted) - set(EVAL_STAGES))
    if unknown:
        raise typer.BadParameter(f"unknown stages {unknown}; known: {', '.join(EVAL_STAGES)}")
    model = model or MODELS_DIR / DEFAULT_MODEL
    pretrained = pretrained or model / "pretrained"
    data = {"pretrain": pretrain_data, "loo": finetune_data, "loo_arm": finetune_data, "unseen": unseen_data,
            "fruit": fruit_data, "arm": arm_data}
    entry = evaluate_model(model, pretrained, {s: data[s] for s in wanted}, loo_epochs=loo_epochs,
                           fired_only=fired_only, plots=plots, stage_roots=loo_arm_data or None)
    print(json.dumps({k: v for k, v in entry.get("stages", {}).items()}, default=str)[:2000])

