"""A shipped model folder: `weights.pt` (state dict) + `card.json` (architecture, classes, data, seed,
command, metrics). Loading rebuilds the network from the card, so weights and card always travel together."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import torch

from services.segmentation.model import UNet, UNetConfig

MODELS_DIR = Path(__file__).parent / "models"
DEFAULT_MODEL_ID = "unet-rig-v3"
WEIGHTS, CARD = "weights.pt", "card.json"


class ModelFolderError(FileNotFoundError):
    pass


@dataclass
class LoadedModel:
    model_id: str
    network: UNet
    classes: list[str]
    card: dict


def save_model(folder: Path, network: UNet, classes: list[str], card: dict) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    torch.save(network.state_dict(), folder / WEIGHTS)
    full = {"model_id": folder.name, "architecture": "unet", "config": network.config.to_dict(),
            "classes": classes, **card}
    (folder / CARD).write_text(json.dumps(full, indent=2) + "\n")


def load_model(folder: Path) -> LoadedModel:
    if not (folder / WEIGHTS).is_file() or not (folder / CARD).is_file():
        raise ModelFolderError(f"{folder} needs {WEIGHTS} and {CARD} (train one: tactex train segmentation)")
    card = json.loads((folder / CARD).read_text())
    network = UNet(UNetConfig.from_dict(card["config"]))
    network.load_state_dict(torch.load(folder / WEIGHTS, map_location="cpu", weights_only=True))
    network.eval()
    return LoadedModel(card["model_id"], network, list(card["classes"]), card)


def update_card(folder: Path, **fields: object) -> None:
    card = json.loads((folder / CARD).read_text())
    card.update(fields)
    (folder / CARD).write_text(json.dumps(card, indent=2) + "\n")
