"""The training loop: AdamW with two learning-rate groups, ReduceLROnPlateau once per epoch on the
validation loss, the anti-collapse loss in Shore 00 units, seeded augmentation; best epoch kept."""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Literal

import numpy as np
import torch

from services.tactile.hardness.augment import Augmentation
from services.tactile.hardness.cache import EncodedSet
from services.tactile.hardness.loss import anti_collapse_loss
from services.tactile.hardness.models import OUTPUT_SCALE, HardnessNet
from services.tactile.hardness.sequences import mirror_mean, normalize, to_unit_tensor, with_mirror

Stage = Literal["pretrain", "finetune"]


@dataclass
class TrainConfig:
    """Everything a run depends on (recorded in the model card). Defaults are the CPU default's."""

    arch: str
    stage: Stage = "pretrain"
    epochs: int = 10
    input_size: int = 64
    frames: int = 2
    batch_size: int = 16
    lr_body: float = 5e-4  # backbone + sequence encoder
    lr_head: float = 1e-3  # regression head
    weight_decay: float = 1e-4
    plateau_factor: float = 0.2
    plateau_patience: int = 1
    seed: int = 0
    bf16: bool = False
    threads: int = 1
    # fine-tuning only: pretraining presses replayed per fine-tuning press, so a few objects of one
    # narrow hardness band do not pull every prediction towards their mean (see runs.finetune)
    rehearsal: float = 0.0
    augmentation: Augmentation = field(default_factory=Augmentation)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> TrainConfig:
        data = dict(data)
        data["augmentation"] = Augmentation(**data.get("augmentation", {}))
        return cls(**data)


@dataclass
class TrainResult:
    history: list[dict]
    best_epoch: int
    best_val_loss: float
    seconds: float


def batch_tensor(x: np.ndarray, indices: np.ndarray) -> torch.Tensor:
    """uint8 rows (sorted for memory-mapped reads) → B×T×3×H×W in [0, 1]."""
    return to_unit_tensor(np.ascontiguousarray(x[np.sort(indices)]))


def predict(model: HardnessNet, data: EncodedSet, batch_size: int = 64, bf16: bool = False,
            mirror: bool = False) -> np.ndarray:
    """Shore 00 predictions (eval mode, no augmentation) in the order of `data`; with `mirror`, each the mean
    over the press and its left-right mirror (how the product reads a model trained on flips)."""
    model.eval()
    out = []
    with torch.inference_mode(), torch.autocast("cpu", torch.bfloat16, enabled=bf16):
        for start in range(0, len(data), batch_size):
            x = normalize(to_unit_tensor(np.ascontiguousarray(data.x[start:start + batch_size])))
            out.append(mirror_mean(model(with_mirror(x, mirror)).float(), mirror) * OUTPUT_SCALE)
    return torch.cat(out).numpy() if out else np.empty(0, np.float32)


def validation_loss(model: HardnessNet, data: EncodedSet, bf16: bool) -> float:
    pred = torch.from_numpy(predict(model, data, bf16=bf16))
    return float(anti_collapse_loss(pred, torch.from_numpy(np.asarray(data.shore00, np.float32))))


def epoch_batches(n: int, batch_size: int, rng: np.random.Generator) -> list[np.ndarray]:
    """A shuffled epoch; a last batch of one is dropped (the batch variance needs two)."""
    order = rng.permutation(n)
    return [b for b in np.array_split(order, range(batch_size, n, batch_size)) if len(b) >= 2]


def make_optimizer(model: HardnessNet, config: TrainConfig) -> torch.optim.AdamW:
    return torch.optim.AdamW([{"params": model.body_parameters(), "lr": config.lr_body},
                              {"params": model.head_parameters(), "lr": config.lr_head}],
                             weight_decay=config.weight_decay)


def train(model: HardnessNet, config: TrainConfig, train_set: EncodedSet, val_set: EncodedSet,
          log: Callable[[str], None] = print) -> TrainResult:
    """Train in place; at the end the model holds the weights of the epoch with the lowest val loss."""
    if len(train_set) < 2:
        raise ValueError(f"training needs at least 2 presses, got {len(train_set)} (wrong split or dataset?)")
    torch.set_num_threads(config.threads)
    rng = np.random.default_rng(config.seed)
    generator = torch.Generator().manual_seed(config.seed)
    optimizer = make_optimizer(model, config)
    scheduler = torch.optim.lr_scheduler.ReduceLROnPlateau(optimizer, mode="min", factor=config.plateau_factor,
                                                           patience=config.plateau_patience)
    targets = torch.from_numpy(np.asarray(train_set.shore00, np.float32))
    history: list[dict] = []
    best = (float("inf"), 0, copy.deepcopy(model.state_dict()))
    start = time.perf_counter()
    for epoch in range(1, config.epochs + 1):
        model.train()
        t0, total, count = time.perf_counter(), 0.0, 0
        for indices in epoch_batches(len(train_set), config.batch_size, rng):
            indices = np.sort(indices)
            x = normalize(config.augmentation(batch_tensor(train_set.x, indices), generator))
            with torch.autocast("cpu", torch.bfloat16, enabled=config.bf16):
                out = model(x)
            loss = anti_collapse_loss(out.float() * OUTPUT_SCALE, targets[indices])
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            total, count = total + loss.item() * len(indices), count + len(indices)
        # a split too small for the batch variance (tiny test sets) falls back to the training loss
        val = validation_loss(model, val_set, config.bf16) if len(val_set) >= 2 else total / max(count, 1)
        scheduler.step(val)  # once per epoch, on the validation loss
        lrs = [g["lr"] for g in optimizer.param_groups]
        history.append({"epoch": epoch, "train_loss": total / max(count, 1), "val_loss": val,
                        "lr_body": lrs[0], "lr_head": lrs[1], "seconds": time.perf_counter() - t0})
        log(f"epoch {epoch}/{config.epochs} train {total / max(count, 1):.2f} val {val:.2f} "
            f"lr {lrs[0]:.1e}/{lrs[1]:.1e} {time.perf_counter() - t0:.0f}s")
        if val < best[0]:
            best = (val, epoch, copy.deepcopy(model.state_dict()))
    model.load_state_dict(best[2])
    return TrainResult(history, best[1], best[0], time.perf_counter() - start)
