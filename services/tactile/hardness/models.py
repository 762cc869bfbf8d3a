"""Hardness regressors by name: a CNN backbone per frame, a temporal encoder over the frames, a head.

Every model maps B×T×3×H×W (T difference frames, ImageNet-normalised) to B normalised hardness values
(Shore 00 / 100). `features` (the backbone, run once per frame) and `temporal` (sequence encoder + head,
the part with dropout) are separate so MC-dropout sampling can reuse one backbone pass.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import torch
from torch import nn
from torchvision import models as tv

OUTPUT_SCALE = 100.0  # model output × 100 = Shore 00
OUTPUT_START = 0.5  # the last bias starts at mid-scale (Shore 00 50), so early gradients are about shape


class UnknownArchitecture(ValueError):
    """An architecture name that is not in the registry."""


def _resnet(name: str) -> Callable[[], tuple[nn.Module, int]]:
    def build() -> tuple[nn.Module, int]:
        net = getattr(tv, name)(weights=None)
        width = net.fc.in_features
        net.fc = nn.Identity()  # "no FC": global average pool output
        return net, width
    return build


def _vgg16() -> tuple[nn.Module, int]:
    net = tv.vgg16(weights=None)
    return nn.Sequential(net.features, nn.AdaptiveAvgPool2d(1), nn.Flatten()), 512


def _convnext_tiny() -> tuple[nn.Module, int]:
    net = tv.convnext_tiny(weights=None)
    return nn.Sequential(net.features, net.avgpool, net.classifier[0], nn.Flatten()), 768  # features + LayerNorm2d


def _mobilenet_v3_small() -> tuple[nn.Module, int]:
    net = tv.mobilenet_v3_small(weights=None)
    for module in net.modules():  # torchvision's momentum 0.01 needs ~1000s of steps before eval mode is usable
        if isinstance(module, nn.BatchNorm2d):
            module.momentum = 0.1
    return nn.Sequential(net.features, net.avgpool, nn.Flatten()), 576


BACKBONES: dict[str, Callable[[], tuple[nn.Module, int]]] = {
    "vgg16": _vgg16, "resnet18": _resnet("resnet18"), "resnet34": _resnet("resnet34"),
    "resnet50": _resnet("resnet50"), "resnet101": _resnet("resnet101"), "convnext_tiny": _convnext_tiny,
    "mobilenet_v3_small": _mobilenet_v3_small,
}


def mlp_head(width: int) -> nn.Sequential:
    """TactEx's regression head: width→256→128→32→1, LayerNorm + ReLU, dropout 0.2 then 0.1."""
    return nn.Sequential(
        nn.Linear(width, 256), nn.LayerNorm(256), nn.ReLU(), nn.Dropout(0.2),
        nn.Linear(256, 128), nn.LayerNorm(128), nn.ReLU(), nn.Dropout(0.1),
        nn.Linear(128, 32), nn.ReLU(), nn.Linear(32, 1))


class LstmTemporal(nn.Module):
    """LSTM over the frame features; the last step goes to the head."""

    def __init__(self, width: int, hidden: int, layers: int) -> None:
        super().__init__()
        self.lstm = nn.LSTM(width, hidden, num_layers=layers, batch_first=True, dropout=0.2 if layers > 1 else 0.0)
        self.head = mlp_head(hidden)

    def forward(self, feats: torch.Tensor) -> torch.Tensor:
        out, _ = self.lstm(feats)
        return self.head(out[:, -1]).squeeze(-1)


class TransformerTemporal(nn.Module):
    """Linear to d 256 → Transformer encoder (2 layers, 4 heads, FF 512, dropout 0.1) → mean pool → 128 → 1."""

    def __init__(self, width: int, d_model: int = 256, layers: int = 2, heads: int = 4, ff: int = 512) -> None:
        super().__init__()
        self.project = nn.Linear(width, d_model)
        layer = nn.TransformerEncoderLayer(d_model, heads, ff, dropout=0.1, batch_first=True)
        self.encoder = nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)
        self.head = nn.Sequential(nn.Linear(d_model, 128), nn.ReLU(), nn.Dropout(0.1), nn.Linear(128, 1))

    def forward(self, feats: torch.Tensor) -> torch.Tensor:
        return self.head(self.encoder(self.project(feats)).mean(dim=1)).squeeze(-1)


class HardnessNet(nn.Module):
    """backbone per frame → temporal encoder → one value per sequence (Shore 00 / 100)."""

    def __init__(self, backbone: nn.Module, temporal: nn.Module) -> None:
        super().__init__()
        self.backbone = backbone
        self.temporal = temporal
        last = [m for m in temporal.modules() if isinstance(m, nn.Linear)][-1]
        nn.init.constant_(last.bias, OUTPUT_START)

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """B×T×3×H×W → B×T×F."""
        b, t = x.shape[:2]
        return self.backbone(x.flatten(0, 1)).reshape(b, t, -1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.temporal(self.features(x))

    def head_parameters(self) -> list[nn.Parameter]:
        return list(self.temporal.head.parameters())

    def body_parameters(self) -> list[nn.Parameter]:
        """Backbone and sequence encoder: the lower learning-rate group."""
        head = {id(p) for p in self.head_parameters()}
        return [p for p in self.parameters() if id(p) not in head]


@dataclass(frozen=True)
class Architecture:
    """A registered model: its backbone and temporal encoder, and whether it is the paper's configuration."""

    backbone: str
    temporal: str  # "lstm" or "transformer"
    layers: int
    hidden: int = 512
    paper: bool = True

    def build(self) -> HardnessNet:
        backbone, width = BACKBONES[self.backbone]()
        temporal: nn.Module = (LstmTemporal(width, self.hidden, self.layers) if self.temporal == "lstm"
                               else TransformerTemporal(width, layers=self.layers))
        return HardnessNet(backbone, temporal)


ARCHITECTURES: dict[str, Architecture] = {
    "vgg16_lstm3": Architecture("vgg16", "lstm", 3),
    "resnet34_lstm1": Architecture("resnet34", "lstm", 1),
    "resnet34_lstm3": Architecture("resnet34", "lstm", 3),
    "resnet50_lstm1": Architecture("resnet50", "lstm", 1),
    "resnet50_lstm3": Architecture("resnet50", "lstm", 3),
    "resnet101_lstm1": Architecture("resnet101", "lstm", 1),
    "resnet101_lstm3": Architecture("resnet101", "lstm", 3),
    "convnext_transformer": Architecture("convnext_tiny", "transformer", 2),
    # CPU defaults (not in the paper): small backbones that train on 2 cores in minutes
    "mobilenetv3s_lstm3": Architecture("mobilenet_v3_small", "lstm", 3, hidden=256, paper=False),
    "resnet18_lstm3": Architecture("resnet18", "lstm", 3, paper=False),
}
CPU_DEFAULT = "mobilenetv3s_lstm3"


def build_model(arch: str, backbone_weights: Path | str | None = None) -> HardnessNet:
    """A model by registry name, randomly initialised; `backbone_weights` loads a local torchvision
    state_dict (e.g. ImageNet weights a user has) into the backbone — nothing is downloaded."""
    if arch not in ARCHITECTURES:
        raise UnknownArchitecture(f"unknown architecture {arch!r}; known: {', '.join(sorted(ARCHITECTURES))}")
    model = ARCHITECTURES[arch].build()
    if backbone_weights is not None:
        load_backbone_weights(model, Path(backbone_weights))
    return model


def load_backbone_weights(model: HardnessNet, path: Path) -> None:
    """Copy a torchvision classification state_dict into the backbone, by matching names and shapes
    (the classifier/fc entries the backbone does not have are ignored)."""
    state = torch.load(path, map_location="cpu", weights_only=True)
    own = model.backbone.state_dict()
    renamed = _match_names(state, own)
    if not renamed:
        raise ValueError(f"{path}: no tensor matches the {type(model.backbone).__name__} backbone")
    own.update(renamed)
    model.backbone.load_state_dict(own)


def _match_names(state: dict[str, torch.Tensor], own: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    # torchvision names ("features.0.0.weight", "layer1.0.conv1.weight") vs ours inside an nn.Sequential
    # ("0.0.0.weight" for features wrapped in Sequential): match on the suffix after the first dot too.
    out: dict[str, torch.Tensor] = {}
    for key, value in state.items():
        for candidate in (key, key.split(".", 1)[-1] if key.startswith("features.") else key):
            name = f"0.{candidate}" if f"0.{candidate}" in own and candidate not in own else candidate
            if name in own and own[name].shape == value.shape:
                out[name] = value
                break
    return out
