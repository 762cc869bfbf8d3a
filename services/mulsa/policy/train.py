"""Fit a MULSA policy as the original does: cross-entropy, Adam lr 1e-4, StepLR(3, γ 0.9) stepped once
per epoch, batch 32, inverse class-frequency sampling, and model selection by validation accuracy."""

from __future__ import annotations

import contextlib
import copy
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import torch
from torch import nn
from torch.utils.data import DataLoader

from services.mulsa.policy.data import PolicyDataset
from services.mulsa.policy.model import MulsaPolicy


@dataclass(frozen=True)
class TrainSettings:
    epochs: int = 20
    batch_size: int = 32
    lr: float = 1e-4
    lr_step: int = 3
    lr_gamma: float = 0.9
    seed: int = 0
    samples_per_epoch: int | None = None  # balanced draws per epoch (None: the training set's size)
    max_steps: int | None = None   # cap on optimiser steps per epoch (None: one pass of the sampler)
    bf16: bool = False             # CPU autocast; ~1.3–2× faster on AMX machines (reference/cpu_costs.md)


@dataclass
class TrainResult:
    model: MulsaPolicy                  # with the weights of the selected epoch loaded
    best_epoch: int
    best_val_accuracy: float | None     # None when there was no validation split
    history: list[dict[str, float]] = field(default_factory=list)
    seconds: float = 0.0


def _autocast(enabled: bool) -> contextlib.AbstractContextManager:
    return torch.autocast("cpu", dtype=torch.bfloat16) if enabled else contextlib.nullcontext()


@torch.no_grad()
def accuracy(model: MulsaPolicy, dataset: PolicyDataset, batch_size: int = 64, bf16: bool = False) -> float:
    """Top-1 accuracy at evaluation (centre crop, no jitter, BN in eval mode)."""
    model.eval()
    correct = 0
    for inputs, labels in DataLoader(dataset, batch_size=batch_size, shuffle=False):
        with _autocast(bf16):
            logits = model(inputs).logits
        correct += int((logits.argmax(dim=1) == labels).sum())
    return correct / max(len(dataset), 1)


def train_policy(model: MulsaPolicy, train_set: PolicyDataset, val_set: PolicyDataset | None,
                 settings: TrainSettings, log: Callable[[str], None] = print) -> TrainResult:
    torch.manual_seed(settings.seed)
    sampler = train_set.balanced_sampler(settings.seed, settings.samples_per_epoch)
    loader = DataLoader(train_set, batch_size=settings.batch_size, sampler=sampler,
                        drop_last=sampler.num_samples > settings.batch_size)  # no 1-sample BN batches
    optimiser = torch.optim.Adam(model.parameters(), lr=settings.lr)
    scheduler = torch.optim.lr_scheduler.StepLR(optimiser, step_size=settings.lr_step, gamma=settings.lr_gamma)
    loss_fn = nn.CrossEntropyLoss()
    started = time.perf_counter()
    best_state, best_epoch, best_acc = copy.deepcopy(model.state_dict()), 0, None
    history: list[dict[str, float]] = []
    for epoch in range(1, settings.epochs + 1):
        model.train()
        total, correct, seen = 0.0, 0, 0
        for step, (inputs, labels) in enumerate(loader, start=1):
            with _autocast(settings.bf16):
                logits = model(inputs).logits
                loss = loss_fn(logits.float(), labels)
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            optimiser.step()
            total += loss.item() * len(labels)
            correct += int((logits.argmax(dim=1) == labels).sum())
            seen += len(labels)
            if settings.max_steps is not None and step >= settings.max_steps:
                break
        scheduler.step()  # once per epoch
        row = {"epoch": epoch, "train_loss": total / max(seen, 1), "train_accuracy": correct / max(seen, 1),
               "lr": optimiser.param_groups[0]["lr"], "seconds": time.perf_counter() - started}
        if val_set is not None and len(val_set):
            row["val_accuracy"] = accuracy(model, val_set, bf16=settings.bf16)
            if best_acc is None or row["val_accuracy"] > best_acc:
                best_state, best_epoch, best_acc = copy.deepcopy(model.state_dict()), epoch, row["val_accuracy"]
        else:  # no validation split: keep the last epoch
            best_state, best_epoch = copy.deepcopy(model.state_dict()), epoch
        history.append(row)
        log(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()))
    model.load_state_dict(best_state)
    model.eval()
    return TrainResult(model, best_epoch, best_acc, history, time.perf_counter() - started)
