"""Shared by the MULSA tests: a tiny untrained policy saved with the real checkpoint code."""

from __future__ import annotations

from pathlib import Path

import torch

from services.mulsa.policy.checkpoints import save_checkpoint
from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.registry import make_config


def tiny_policy(folder: Path, name: str = "mulsa", seed: int = 0) -> Path:
    torch.manual_seed(seed)
    model = MulsaPolicy(make_config(name, "packing", "cpu", resize=(24, 32), crop=(20, 28), hidden=64))
    save_checkpoint(folder, model, seed=0, command="tests: untrained", metrics={})
    return folder
