"""Tiny generated datasets (shared by the module's tests) and a tiny saved model."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from services.tactile.datasets import generate
from services.tactile.hardness.checkpoint import save_checkpoint
from services.tactile.hardness.models import build_model
from services.tactile.hardness.runs import default_config


@pytest.fixture(scope="session")
def tiny_datasets(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """hardness-pretrain (8), hardness-finetune (7: one pose per object), unseen shapes (3)."""
    root = tmp_path_factory.mktemp("hardness-data")
    out = {}
    for name, n in (("hardness-pretrain", 8), ("hardness-finetune", 7), ("hardness-unseen-shapes", 3)):
        generate(name, root / name, n=n, seed=0, progress=False)
        out[name] = root / name
    return out


@pytest.fixture
def tiny_model(tmp_path: Path) -> Path:
    """A randomly initialised CPU-default model saved as a model folder (input 64 px, 2 frames)."""
    config = default_config("mobilenetv3s_lstm3", "finetune", input_size=64)
    torch.manual_seed(0)
    model = build_model(config.arch)
    return save_checkpoint(tmp_path / "tiny-model", model, {"arch": config.arch, "config": config.to_dict(),
                                                            "picks": [1, 7], "seed": 0})
