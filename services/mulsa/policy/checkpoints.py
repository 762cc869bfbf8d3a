"""Policy checkpoints: `policy.pt` (the state dict) beside `card.json` (model, config, task, seed,
command, metrics, weights hash). Loading rebuilds the model from the card's config and checks the hash,
so a reloaded policy is bit-identical to the saved one."""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any

import torch

from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.model import MulsaPolicy, count_parameters

WEIGHTS = "policy.pt"
CARD = "card.json"


class CheckpointError(ValueError):
    """A checkpoint folder that is missing files or whose weights do not match its card."""


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def save_checkpoint(folder: Path | str, model: MulsaPolicy, *, seed: int, command: str,
                    metrics: dict[str, Any], extra: dict[str, Any] | None = None) -> Path:
    """Write the weights and the card into FOLDER (created); returns the card's path."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    weights = folder / WEIGHTS
    partial = folder / f".{WEIGHTS}.{os.getpid()}.tmp"  # a crash mid-write never leaves a half file
    torch.save({k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}, partial)
    os.replace(partial, weights)
    config = model.config
    card = {"model": config.model, "task": config.task, "profile": config.profile, "config": config.to_dict(),
            "seed": seed, "command": command, "metrics": metrics, "parameters": count_parameters(model),
            "weights": WEIGHTS, "weights_sha256": _sha256(weights), "torch": torch.__version__,
            "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), **(extra or {})}
    path = folder / CARD
    path.write_text(json.dumps(card, indent=2) + "\n")
    return path


def load_card(folder: Path | str) -> dict[str, Any]:
    path = Path(folder) / CARD
    if not path.is_file():
        raise CheckpointError(f"no {CARD} in {folder}")
    return json.loads(path.read_text())


def load_checkpoint(folder: Path | str) -> tuple[MulsaPolicy, dict[str, Any]]:
    """The policy (in eval mode) and its card."""
    folder = Path(folder)
    card = load_card(folder)
    weights = folder / card.get("weights", WEIGHTS)
    if not weights.is_file():
        raise CheckpointError(f"card in {folder} names {weights.name}, which is missing")
    if _sha256(weights) != card["weights_sha256"]:
        raise CheckpointError(f"{weights} does not match the hash in its card")
    model = MulsaPolicy(PolicyConfig.from_dict(card["config"]))
    model.load_state_dict(torch.load(weights, map_location="cpu", weights_only=True), strict=True)
    return model.eval(), card
