"""A model folder: `weights.pt` (state_dict) + `card.json` (architecture, config, data, seed, command,
metrics). Saving and loading are exact: a reloaded model gives bit-identical outputs."""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import torch
import torchvision

from services.tactile.hardness.models import HardnessNet, build_model

WEIGHTS = "weights.pt"
CARD = "card.json"


class CheckpointError(ValueError):
    """A folder that is not a hardness model (no weights or card, or a card that does not fit)."""


def command_line() -> str:
    program = Path(sys.argv[0]).name
    return " ".join(["tactex", *sys.argv[1:]] if program == "tactex" else ["python", *sys.orig_argv[1:]])


def save_checkpoint(folder: Path | str, model: HardnessNet, card: dict[str, Any]) -> Path:
    """Write weights (float32 state_dict) and the card (plus versions and time) atomically."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{WEIGHTS}.{os.getpid()}.tmp"
    torch.save(model.state_dict(), tmp)
    os.replace(tmp, folder / WEIGHTS)
    full = {"model_id": folder.name, **card,
            "versions": {"python": platform.python_version(), "torch": torch.__version__,
                         "torchvision": torchvision.__version__},
            "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    (folder / CARD).write_text(json.dumps(full, indent=1) + "\n")
    return folder


def read_card(folder: Path | str) -> dict[str, Any]:
    path = Path(folder) / CARD
    if not path.is_file():
        raise CheckpointError(f"{folder}: no {CARD}")
    return json.loads(path.read_text())


def load_checkpoint(folder: Path | str) -> tuple[HardnessNet, dict[str, Any]]:
    """(model in eval mode, card) of a model folder."""
    folder = Path(folder)
    card = read_card(folder)
    if not (folder / WEIGHTS).is_file():
        raise CheckpointError(f"{folder}: no {WEIGHTS}")
    model = build_model(card["arch"])
    model.load_state_dict(torch.load(folder / WEIGHTS, map_location="cpu", weights_only=True))
    return model.eval(), card
