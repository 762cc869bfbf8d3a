"""Every registered architecture: forward shape, parameter groups, local backbone weights."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from torchvision import models as tv

from services.tactile.hardness.models import ARCHITECTURES, OUTPUT_START, UnknownArchitecture, build_model

LIGHT = ["mobilenetv3s_lstm3", "resnet18_lstm3", "resnet34_lstm1", "resnet34_lstm3"]
HEAVY = sorted(set(ARCHITECTURES) - set(LIGHT))


def _check_forward(arch: str, frames: int = 2) -> None:
    torch.manual_seed(0)
    model = build_model(arch).eval()
    with torch.inference_mode():
        out = model(torch.randn(2, frames, 3, 64, 64))
    assert out.shape == (2,) and torch.isfinite(out).all()
    body, head = model.body_parameters(), model.head_parameters()
    assert len(body) + len(head) == len(list(model.parameters())) and head and body
    assert {id(p) for p in body}.isdisjoint({id(p) for p in head})


@pytest.mark.parametrize("arch", LIGHT)
def test_light_architectures_forward(arch: str) -> None:
    _check_forward(arch)


@pytest.mark.slow
@pytest.mark.parametrize("arch", HEAVY)
def test_paper_architectures_forward(arch: str) -> None:
    _check_forward(arch, frames=4)


def test_registry_has_the_paper_models_and_refuses_unknown_names() -> None:
    assert {"vgg16_lstm3", "resnet34_lstm1", "resnet34_lstm3", "resnet50_lstm1", "resnet50_lstm3", "resnet101_lstm1",
            "resnet101_lstm3", "convnext_transformer"} <= {a for a, spec in ARCHITECTURES.items() if spec.paper}
    with pytest.raises(UnknownArchitecture, match="known:"):
        build_model("resnet9000")


def test_output_starts_at_mid_scale() -> None:
    head = build_model("mobilenetv3s_lstm3").temporal.head
    assert head[-1].bias.item() == OUTPUT_START


def test_local_backbone_weights_are_loaded_by_path(tmp_path: Path) -> None:
    torch.manual_seed(1)
    reference = tv.mobilenet_v3_small(weights=None)
    torch.save(reference.state_dict(), tmp_path / "mnv3s.pth")
    model = build_model("mobilenetv3s_lstm3", backbone_weights=tmp_path / "mnv3s.pth")
    ours = model.backbone[0].state_dict()
    assert all(torch.equal(v, reference.features.state_dict()[k]) for k, v in ours.items())
    resnet = tv.resnet18(weights=None)
    torch.save(resnet.state_dict(), tmp_path / "r18.pth")
    loaded = build_model("resnet18_lstm3", backbone_weights=tmp_path / "r18.pth")
    assert torch.equal(loaded.backbone.conv1.weight, resnet.conv1.weight)
    torch.save({"nothing": torch.zeros(1)}, tmp_path / "bad.pth")
    with pytest.raises(ValueError, match="no tensor matches"):
        build_model("resnet18_lstm3", backbone_weights=tmp_path / "bad.pth")
