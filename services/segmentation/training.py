"""Training of the dense segmenter on rig renders: seeded object-centred crops, cross-entropy, AdamW
with a one-cycle schedule; validation mIoU on the dataset's last scenes; saves weights + model card.
`depth` trains an RGB-D network (renders with depth needed); from an RGB `init` it starts as that model."""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch._dynamo  # noqa: F401 - see below
from torch.nn import functional

from services.segmentation.dataset import Sample, read_sample, sample_paths
from services.segmentation.inference import depth_plane, predict_classes
from services.segmentation.labels import PRODUCE_CLASSES
from services.segmentation.metrics import class_iou
from services.segmentation.model import UNet, UNetConfig, with_depth_input
from services.segmentation.store import load_model, save_model

log = logging.getLogger(__name__)
# Optimisers import torch._dynamo → triton on first use; triton's import segfaults once MuJoCo's EGL context
# exists in the process (seen with `tactex train segmentation` rendering first). Importing it here, before
# any rendering, avoids that.


@dataclass(frozen=True)
class TrainConfig:
    steps: int = 500
    batch: int = 8
    crop: int = 192  # a multiple of the network stride
    lr: float = 3e-3
    weight_decay: float = 1e-4
    seed: int = 0
    threads: int = 1  # on a shared 2-core machine one thread beats two (measured, cpu_costs contention)
    val_fraction: float = 0.1
    object_crop_p: float = 0.8  # crops centred on an object pixel, else anywhere
    background_weight: float = 1.0  # < 1 puts the loss on telling kinds apart rather than on the table
    widths: tuple[int, ...] = field(default_factory=lambda: UNetConfig(classes=1).widths)
    fold: int = UNetConfig(classes=1).fold
    depth: bool = False  # RGB-D input


def split(paths: list[Path], val_fraction: float) -> tuple[list[Path], list[Path]]:
    n_val = max(1, round(len(paths) * val_fraction)) if len(paths) > 1 and val_fraction > 0 else 0
    return paths[: len(paths) - n_val], paths[len(paths) - n_val:]


class NoDepthInRenders(ValueError):
    """An RGB-D model was asked for on renders made without depth."""


class CropSampler:
    """Seeded random crops (with flips) from samples held in memory; with `config.depth` the depth plane
    travels as a fourth image channel."""

    def __init__(self, samples: list[Sample], config: TrainConfig) -> None:
        self.samples, self.config = samples, config
        self.rng = np.random.default_rng(config.seed)
        self.objects = [np.argwhere(s.classes > 0) for s in samples]
        # uint8 RGB + float32 depth plane kept apart, so RGB-only training holds no float copies
        self.depth = [depth_plane(s.depth) for s in samples] if config.depth else None

    def _one(self) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        i = int(self.rng.integers(len(self.samples)))
        sample, size = self.samples[i], self.config.crop
        h, w = sample.classes.shape
        if len(self.objects[i]) and self.rng.random() < self.config.object_crop_p:
            cy, cx = self.objects[i][self.rng.integers(len(self.objects[i]))]
            jitter = self.rng.integers(-size // 4, size // 4 + 1, 2)  # the object anywhere near the middle
            cy, cx = cy + jitter[0], cx + jitter[1]
        else:
            cy, cx = self.rng.integers(h), self.rng.integers(w)
        y0, x0 = int(np.clip(cy - size // 2, 0, h - size)), int(np.clip(cx - size // 2, 0, w - size))
        window = (slice(y0, y0 + size), slice(x0, x0 + size))
        rgb, label = sample.rgb[window], sample.classes[window]
        depth = self.depth[i][window] if self.depth is not None else None
        flips = []
        if self.rng.random() < 0.5:
            flips.append((slice(None), slice(None, None, -1)))
        if self.rng.random() < 0.5:
            flips.append((slice(None, None, -1),))
        for flip in flips:
            rgb, label = rgb[flip], label[flip]
            depth = depth[flip] if depth is not None else None
        return rgb, label, depth

    def batch(self) -> tuple[torch.Tensor, torch.Tensor]:
        crops = [self._one() for _ in range(self.config.batch)]
        rgb = np.stack([c[0] for c in crops])
        label = np.stack([c[1] for c in crops])
        gain = self.rng.uniform(0.9, 1.1, (len(crops), 1, 1, 1))  # exposure jitter; hue is the class cue, kept
        x = torch.from_numpy(np.clip(rgb.astype(np.float32) / 255.0 * gain, 0, 1).astype(np.float32))
        x = x.permute(0, 3, 1, 2)
        if self.depth is not None:
            x = torch.cat([x, torch.from_numpy(np.stack([c[2] for c in crops]))[:, None]], dim=1)
        return x.contiguous(), torch.from_numpy(label.astype(np.int64))


def validate(network: UNet, samples: list[Sample]) -> dict:
    network.eval()
    ious = [class_iou(predict_classes(network, s.rgb, s.depth)[0], s.classes, len(PRODUCE_CLASSES)) for s in samples]
    per_class: dict[str, list[float]] = {}
    for iou in ious:
        for c, value in iou.items():
            per_class.setdefault(PRODUCE_CLASSES[c], []).append(value)
    means = {k: round(float(np.mean(v)), 4) for k, v in sorted(per_class.items())}
    objects = [v for k, v in means.items() if k != PRODUCE_CLASSES[0]]
    return {"val_scenes": len(samples), "val_mean_class_iou": round(float(np.mean(objects)), 4) if objects else None,
            "val_class_iou": means}


def train(data: Path, out: Path, config: TrainConfig, command: str = "", data_card: dict | None = None,
          init: Path | None = None) -> dict:
    """Train on the scenes in `data` (from the model folder `init` when given); writes `out/weights.pt` and
    `out/card.json`; returns the card."""
    torch.manual_seed(config.seed)
    torch.set_num_threads(config.threads)
    paths = sample_paths(data)
    if not paths:
        raise FileNotFoundError(f"no scenes in {data} (render them first)")
    train_paths, val_paths = split(paths, config.val_fraction)
    train_samples = [read_sample(p) for p in train_paths]
    if config.depth and any(s.depth is None for s in train_samples):
        raise NoDepthInRenders(f"{data} holds renders without depth; render an RGB-D set into a new folder")
    sampler = CropSampler(train_samples, config)
    network_config = UNetConfig(classes=len(PRODUCE_CLASSES), widths=config.widths, fold=config.fold,
                                depth=config.depth)
    network = UNet(network_config)
    history: list[dict] = []
    if init is not None:
        start_from = load_model(init)
        state = start_from.network.state_dict()
        if config.depth and not start_from.network.config.depth:
            state = with_depth_input(state, network_config)
        network.load_state_dict(state)
        history = [*start_from.card.get("history", []), {**start_from.card["train"],
                                                         "command": start_from.card.get("command", "")}]
    weights = torch.ones(len(PRODUCE_CLASSES))
    weights[0] = config.background_weight
    optimiser = torch.optim.AdamW(network.parameters(), lr=config.lr, weight_decay=config.weight_decay)
    schedule = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=config.lr, total_steps=config.steps,
                                                   pct_start=0.15)
    start, losses = time.monotonic(), []
    network.train()
    for step in range(config.steps):
        x, y = sampler.batch()
        loss = functional.cross_entropy(network(x), y, weight=weights)
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        schedule.step()
        losses.append(loss.item())
        if step % 25 == 0 or step == config.steps - 1:
            log.info("step %d/%d loss %.4f (%.1f s)", step, config.steps, np.mean(losses[-25:]),
                     time.monotonic() - start)
    seconds = time.monotonic() - start
    metrics = validate(network, [read_sample(p) for p in val_paths]) if val_paths else {}
    card = {"train": {**asdict(config), "train_scenes": len(train_paths), "seconds": round(seconds, 1),
                      "final_loss": round(float(np.mean(losses[-25:])), 4)},
            "data": {"folder": str(data), **(data_card or {})}, "command": command, "validation": metrics,
            "history": history}  # earlier runs this one started from (init), oldest first
    save_model(out, network, list(PRODUCE_CLASSES), card)
    return card
