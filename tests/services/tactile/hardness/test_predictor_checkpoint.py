"""Checkpoints reload bit-identically; the predictor validates presses and gives seeded MC uncertainty."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
import torch

from services.tactile.datasets import DatasetIndex
from services.tactile.hardness.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from services.tactile.hardness.predictor import DEFAULT_MODEL, MODELS_DIR, HardnessPredictor, PressShapeError


def test_reload_is_bit_identical(tiny_model: Path, tmp_path: Path) -> None:
    model, card = load_checkpoint(tiny_model)
    x = torch.randn(3, 2, 3, 64, 64)
    with torch.inference_mode():
        first = model(x)
    again, _ = load_checkpoint(save_checkpoint(tmp_path / "copy", model, card))
    with torch.inference_mode():
        assert torch.equal(first, again(x))
    assert all(torch.equal(a, b) for a, b in zip(model.state_dict().values(), again.state_dict().values(),
                                                 strict=True))


def test_missing_files_raise_typed_errors(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="no card.json"):
        load_checkpoint(tmp_path)


def _press(size: int = 96) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    return (rng.integers(0, 256, (size, size, 3), dtype=np.uint8),
            rng.integers(0, 256, (8, size, size, 3), dtype=np.uint8))


def test_predictor_shapes_and_seeded_uncertainty(tiny_model: Path) -> None:
    predictor = HardnessPredictor.load(tiny_model)
    assert predictor.model_id == "tiny-model" and predictor.press_frames == 8
    reference, frames = _press()
    value, spread = predictor.predict(reference, frames, samples=16)
    assert isinstance(value, float) and np.isfinite(value) and spread > 0
    assert predictor.predict(reference, frames, samples=16) == (value, spread)  # seeded draws
    assert predictor.predict(reference, frames, samples=1) == (value, 0.0)  # estimate is the dropout-off output
    values, spreads = predictor.predict_batch(np.stack([reference, reference]), np.stack([frames, frames]))
    assert values.shape == spreads.shape == (2,) and values[0] == pytest.approx(value, abs=1e-4)


@pytest.mark.parametrize(("reference", "frames", "message"), [
    (np.zeros((96, 96, 3), np.float32), np.zeros((8, 96, 96, 3), np.uint8), "uint8"),
    (np.zeros((96, 96, 3), np.uint8), np.zeros((7, 96, 96, 3), np.uint8), "8×H×W×3"),
    (np.zeros((48, 48, 3), np.uint8), np.zeros((8, 48, 48, 3), np.uint8), "at least 64"),
    (np.zeros((96, 80, 3), np.uint8), np.zeros((8, 96, 80, 3), np.uint8), "square"),
    (np.zeros((96, 96, 3), np.uint8), np.zeros((8, 80, 80, 3), np.uint8), "do not match"),
    (np.zeros((96, 96), np.uint8), np.zeros((8, 96, 96), np.uint8), "H×W×3"),
])
def test_predictor_rejects_malformed_presses(tiny_model: Path, reference: np.ndarray, frames: np.ndarray,
                                             message: str) -> None:
    predictor = HardnessPredictor.load(tiny_model)
    with pytest.raises(PressShapeError, match=message):
        predictor.predict(reference, frames)
    assert issubclass(PressShapeError, ValueError)


def test_a_model_trained_on_flips_reads_a_press_and_its_mirror_alike(tiny_datasets: dict[str, Path]) -> None:
    mirrored, plain = HardnessPredictor.default(), HardnessPredictor.default(mirror=False)
    assert mirrored.mirror and not plain.mirror  # the shipped recipe flips (Augmentation.hflip)
    reference, frames, _ = DatasetIndex(tiny_datasets["hardness-finetune"]).load(0)
    size = mirrored.input_size  # pre-sized, so the predictor does not resize and mirroring is exact
    reference = cv2.resize(reference, (size, size), interpolation=cv2.INTER_AREA)
    frames = np.stack([cv2.resize(f, (size, size), interpolation=cv2.INTER_AREA) for f in frames])
    value, spread = mirrored.predict(reference, frames, samples=8)
    one, _ = plain.predict(reference, frames, samples=1)
    other, _ = plain.predict(reference[:, ::-1], frames[:, :, ::-1], samples=1)
    assert abs(one - other) > 0.1  # the trained model is not mirror-symmetric...
    assert value == pytest.approx((one + other) / 2, abs=1e-3)  # ...its reading is the pair's mean
    again, _ = mirrored.predict(reference[:, ::-1], frames[:, :, ::-1], samples=8)
    assert again == pytest.approx(value, abs=1e-3) and spread > 0  # (the MC draws' masks differ)


def test_mirror_reading_follows_the_training_flips(tiny_model: Path, tmp_path: Path) -> None:
    model, card = load_checkpoint(tiny_model)
    card["config"]["augmentation"]["hflip"] = False
    no_flips = save_checkpoint(tmp_path / "no-flips", model, card)
    assert not HardnessPredictor.load(no_flips).mirror
    assert HardnessPredictor.load(no_flips, mirror=True).mirror  # TACTEX_TACTILE_MIRROR_AVERAGE overrides


def test_shipped_default_predicts_a_dataset_press(tiny_datasets: dict[str, Path]) -> None:
    assert (MODELS_DIR / DEFAULT_MODEL / "card.json").is_file(), "the CPU default model is not shipped"
    predictor = HardnessPredictor.default()
    assert predictor.model_id == DEFAULT_MODEL
    index = DatasetIndex(tiny_datasets["hardness-finetune"])
    reference, frames, _ = index.load(0)
    value, spread = predictor.predict(reference, frames)
    assert 0 < value < 120 and spread >= 0
    assert predictor.card["metrics"]
