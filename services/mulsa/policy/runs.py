"""One training run end to end: read the demonstration splits, fit, keep the best epoch, write the
checkpoint and its card. `tactex train mulsa` is a thin wrapper around `train_run`."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import torch

from services.mulsa.policy.checkpoints import save_checkpoint
from services.mulsa.policy.data import PolicyDataset
from services.mulsa.policy.registry import build_policy, make_config
from services.mulsa.policy.train import TrainSettings, train_policy

SampleReader = Callable[[str], Iterable[dict[str, Any]]]  # split name → contract samples


def dataset_reader(root: Path) -> SampleReader:
    """The real demonstrations: `services.mulsa.datasets.iter_samples` over ROOT."""
    from services.mulsa.datasets import iter_samples

    if not root.is_dir():
        raise FileNotFoundError(f"no MULSA dataset at {root} (generate one with `tactex dataset generate`)")
    return lambda split: iter_samples(root, split)


def _dataset_card(root: Path | None) -> dict[str, Any] | None:
    if root is None:
        return None
    for name in ("card.json", "meta/info.json"):
        if (root / name).is_file():
            return json.loads((root / name).read_text())
    return None


def train_run(task: str, model: str, read: SampleReader, out: Path, *, profile: str = "cpu",
              settings: TrainSettings | None = None, command: str = "", data: Path | None = None,
              overrides: dict[str, Any] | None = None, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Train registered MODEL for TASK and save it to OUT; returns the card's metrics."""
    settings = settings or TrainSettings()
    config = make_config(model, task, profile, **(overrides or {}))
    torch.manual_seed(settings.seed)
    train_set = PolicyDataset(read("train"), config, augment=True, seed=settings.seed)
    val_set = PolicyDataset(read("val"), config)
    if not len(train_set):
        raise ValueError("the training split is empty")
    log(f"{model}/{profile} on {task}: {len(train_set)} train / {len(val_set)} val samples, "
        f"classes present {int((train_set.class_counts() > 0).sum())}/{config.num_actions}")
    result = train_policy(build_policy(config), train_set, val_set if len(val_set) else None, settings, log=log)
    last = result.history[-1]
    metrics = {"best_epoch": result.best_epoch, "val_accuracy": result.best_val_accuracy,
               "train_accuracy_last_epoch": last["train_accuracy"], "train_samples": len(train_set),
               "val_samples": len(val_set), "train_seconds": round(result.seconds, 1), "history": result.history}
    save_checkpoint(out, result.model, seed=settings.seed, command=command, metrics=metrics,
                    extra={"train_settings": asdict(settings), "data": str(data) if data else None,
                           "class_counts": train_set.class_counts().tolist(),  # the prior `policy.prior` undoes
                           "dataset_card": _dataset_card(data)})
    return metrics
