"""The evaluations of TactEx Table 2/3 for one model: pretraining test split, leave-one-object-out
fine-tuning, unseen shapes, and the fruit rank test. Each returns plain figures plus the predictions."""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from services.tactile.hardness.cache import EncodedSet
from services.tactile.hardness.checkpoint import load_checkpoint, read_card
from services.tactile.hardness.metrics import scores
from services.tactile.hardness.runs import default_config, encoded, finetune, leave_one_out
from services.tactile.hardness.statistics import fruit_rank_tests
from services.tactile.hardness.training import TrainConfig, predict


@dataclass
class StageResult:
    """Scores of one (model, stage) and the points behind them (for the scatter plot)."""

    figures: dict
    pred: np.ndarray = field(repr=False)
    true: np.ndarray = field(repr=False)


def _config_of(folder: Path | str) -> TrainConfig:
    return TrainConfig.from_dict(load_checkpoint(folder)[1]["config"])


def on_split(folder: Path | str, data_root: Path | str, split: str | None = "test",
             fired_only: bool = False) -> StageResult:
    """Scores of the model in `folder` on one split of a dataset (None: every press), or on the presses
    of it where the contact rule fired (`not_fired` counts the others either way)."""
    model, _ = load_checkpoint(folder)
    config = _config_of(folder)
    data: EncodedSet = encoded(data_root, config)
    if split is not None:
        data = data.where(lambda r: r.split == split)
    not_fired = sum(not r.contact_fired for r in data.rows)
    if fired_only:
        data = data.where(lambda r: r.contact_fired)
    pred, true = predict(model, data, mirror=config.augmentation.mirror_reading), np.asarray(data.shore00)
    figures = scores(pred, true) | {"dataset": data.dataset["name"], "not_fired": not_fired} | (
        {"fired_only": True} if fired_only else {})
    return StageResult(figures, pred, true)


def loo(pretrained: Path | str, finetune_root: Path | str, epochs: int | None = None, rehearsal: float | None = None,
        log: Callable[[str], None] = print) -> StageResult:
    """Leave-one-object-out: fine-tune the pretrained checkpoint on 6 objects, test on the 7th; per
    object and pooled. `rehearsal`: the fine-tuned model's recipe (None: the stage default)."""
    base = _config_of(pretrained)
    config = default_config(base.arch, "finetune", input_size=base.input_size, frames=base.frames, seed=base.seed,
                            epochs=epochs, bf16=base.bf16, threads=base.threads, rehearsal=rehearsal)
    per_object = leave_one_out(config, finetune_root, pretrained, log)
    pred = np.concatenate([p for p, _ in per_object.values()])
    true = np.concatenate([t for _, t in per_object.values()])
    objects = {g: scores(p, t) | {"median": float(np.median(p)), "truth": float(t[0])}
               for g, (p, t) in per_object.items()}
    return StageResult(scores(pred, true) | {"per_object": objects, "epochs": config.epochs,
                                             "rehearsal": config.rehearsal}, pred, true)


def loo_after_stage(pretrained: Path | str, stage_roots: Sequence[Path | str], stage_config: TrainConfig,
                    finetune_root: Path | str, epochs: int | None = None, rehearsal: float | None = None,
                    log: Callable[[str], None] = print) -> StageResult:
    """Leave-one-object-out from a checkpoint first fine-tuned on other presses of the fine-tuning sensor (the
    rig's arm presses, none of them of the 7 objects): the pretrained checkpoint fine-tuned on `stage_roots` by
    `stage_config`, then `loo` from it (its folds rehearse the stage's presses). The stage's own run is in
    the figures' `stage`."""
    with tempfile.TemporaryDirectory(prefix="hardness-stage-") as folder:
        run = finetune(stage_config, list(stage_roots), pretrained, folder, log=log)
        result = loo(folder, finetune_root, epochs, rehearsal, log)
        card = read_card(folder)
    result.figures["stage"] = {"data": card["data"].get("name"), "path": card["data"].get("path"),
                               "train_presses": card["train_presses"], "epochs": stage_config.epochs,
                               "rehearsal": stage_config.rehearsal, "seed": stage_config.seed,
                               "val": run.metrics["val"]}
    return result


def fruit(folder: Path | str, fruit_root: Path | str, fired_only: bool = False) -> dict:
    """Fruit rank tests on the predictions of the model in `folder` (all presses, or rule-fired only)."""
    model, _ = load_checkpoint(folder)
    config = _config_of(folder)
    data = encoded(fruit_root, config)
    if fired_only:
        data = data.where(lambda r: r.contact_fired)
    pred = predict(model, data, mirror=config.augmentation.mirror_reading)
    groups: dict[tuple[str, str], list[float]] = {}
    for row, value in zip(data.rows, pred, strict=True):
        groups.setdefault((row.kind, row.ripeness or ""), []).append(float(value))
    tests = fruit_rank_tests({k: np.asarray(v) for k, v in groups.items()})
    return {"fired_only": fired_only, "not_fired": sum(not r.contact_fired for r in data.rows), "dataset": data.dataset,
            "kinds": tests}
