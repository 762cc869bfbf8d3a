"""Hardness from one press (reference + C1..C8), for the inference service: a Shore 00 value and an
uncertainty (std over MC-dropout samples, drawn in one batched pass over the temporal part). A model
trained on left-right flipped presses reads each press as the mean over it and its mirror
(`sequences.mirror_mean`), as its evaluation does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from services.tactile.hardness.checkpoint import load_checkpoint
from services.tactile.hardness.models import OUTPUT_SCALE, HardnessNet
from services.tactile.hardness.sequences import (
    PRESS_FRAMES,
    encode_sequence,
    mirror_mean,
    normalize,
    to_unit_tensor,
    with_mirror,
)
from services.tactile.hardness.training import TrainConfig

MODELS_DIR = Path(__file__).resolve().parents[1] / "models"
DEFAULT_MODEL = "mobilenetv3s_lstm3-64-f4"  # the shipped CPU default (services/tactile/models/<id>/)
MC_SEED = 0  # MC-dropout draws are seeded: the same press gives the same uncertainty


class PressShapeError(ValueError):
    """A press whose arrays have the wrong length, size or dtype."""


class HardnessPredictor:
    """A trained hardness model (folder with weights.pt + card.json) ready for single presses."""

    press_frames: int = PRESS_FRAMES

    def __init__(self, model: HardnessNet, card: dict, threads: int | None = 1, mirror: bool | None = None) -> None:
        # one thread: the model is tiny, and on a shared 2-core machine two OpenMP threads wait on each
        # other (measured: a 64 px forward took 35 ms with one thread and 1.1 s with two under load)
        if threads is not None:
            torch.set_num_threads(threads)
        self.model = model.eval()
        self.card = card
        self.model_id: str = card["model_id"]
        self.input_size: int = int(card["config"]["input_size"])
        self.picks: tuple[int, ...] = tuple(card["picks"])
        # None: as the model's training augmentation says (the evaluation's rule)
        self.mirror: bool = (TrainConfig.from_dict(card["config"]).augmentation.mirror_reading
                             if mirror is None else mirror)

    @classmethod
    def load(cls, folder: Path | str, threads: int | None = 1, mirror: bool | None = None) -> HardnessPredictor:
        model, card = load_checkpoint(folder)
        return cls(model, card, threads, mirror)

    @classmethod
    def default(cls, mirror: bool | None = None) -> HardnessPredictor:
        return cls.load(MODELS_DIR / DEFAULT_MODEL, mirror=mirror)

    def predict(self, reference: np.ndarray, frames: np.ndarray, samples: int = 16) -> tuple[float, float]:
        """reference H×W×3 uint8, frames 8×H×W×3 uint8 (H = W ≥ input size) → (Shore 00, uncertainty)."""
        value, spread = self.predict_batch(np.asarray(reference)[None], np.asarray(frames)[None], samples)
        return float(value[0]), float(spread[0])

    def predict_batch(self, references: np.ndarray, frames: np.ndarray, samples: int = 16,
                      ) -> tuple[np.ndarray, np.ndarray]:
        """B×H×W×3, B×8×H×W×3 uint8 → (B,) Shore 00 (dropout off), (B,) std over `samples` MC draws."""
        references, frames = np.asarray(references), np.asarray(frames)
        self._check(references, frames)
        encoded = np.stack([encode_sequence(r, f, self.picks, self.input_size)
                            for r, f in zip(references, frames, strict=True)])
        x = normalize(to_unit_tensor(encoded))
        with torch.inference_mode():
            self.model.eval()
            feats = self.model.features(with_mirror(x, self.mirror))
            value = mirror_mean(self.model.temporal(feats), self.mirror) * OUTPUT_SCALE
            spread = torch.zeros_like(value)
            if samples > 1:
                spread = mirror_mean(self._mc_draws(feats, samples), self.mirror).std(dim=0)
        return value.numpy().astype(np.float64), spread.numpy().astype(np.float64)

    def _mc_draws(self, feats: torch.Tensor, samples: int) -> torch.Tensor:
        """samples × B' Shore 00 with dropout on, for the B' feature rows."""
        # the backbone has no dropout: its features are computed once and repeated for the draws
        b = feats.shape[0]
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(MC_SEED)
            self.model.temporal.train()  # dropout on (the temporal part has no batch norm)
            try:
                draws = self.model.temporal(feats.repeat(samples, 1, 1)) * OUTPUT_SCALE
            finally:
                self.model.temporal.eval()
        return draws.view(samples, b)

    def _check(self, references: np.ndarray, frames: np.ndarray) -> None:
        if references.dtype != np.uint8 or frames.dtype != np.uint8:
            raise PressShapeError(f"reference and frames must be uint8, got {references.dtype} and {frames.dtype}")
        if references.ndim != 4 or references.shape[-1] != 3:
            raise PressShapeError(f"references must be B×H×W×3, got {references.shape}")
        b, h, w = references.shape[:3]
        if frames.ndim != 5 or frames.shape[0] != b or frames.shape[1] != self.press_frames:
            raise PressShapeError(f"frames must be B×{self.press_frames}×H×W×3 with B = {b}, got {frames.shape}")
        if frames.shape[2:] != references.shape[1:]:
            raise PressShapeError(f"frames {frames.shape[2:]} do not match the reference {references.shape[1:]}")
        if h != w or h < self.input_size:
            raise PressShapeError(f"frames must be square and at least {self.input_size} px, got {h}×{w}")
