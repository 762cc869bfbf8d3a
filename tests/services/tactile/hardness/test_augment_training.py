"""Augmentation is seeded and consistent within a sequence; the optimiser groups and the scheduler."""

from __future__ import annotations

import numpy as np
import torch

from services.tactile.hardness.augment import Augmentation
from services.tactile.hardness.models import build_model
from services.tactile.hardness.runs import default_config
from services.tactile.hardness.training import epoch_batches, make_optimizer


def _batch() -> torch.Tensor:
    torch.manual_seed(0)
    return torch.rand(4, 2, 3, 16, 16)


def test_augmentation_is_repeatable_from_the_seed() -> None:
    x, aug = _batch(), Augmentation(vflip=True)
    a = aug(x, torch.Generator().manual_seed(5))
    assert torch.equal(a, aug(x, torch.Generator().manual_seed(5)))
    assert not torch.equal(a, aug(x, torch.Generator().manual_seed(6)))
    assert a.min() >= 0 and a.max() <= 1 and not torch.equal(a, x)


def test_one_draw_per_sequence_applies_to_all_its_frames() -> None:
    x = _batch()
    x[:, 1] = x[:, 0]  # both frames of each sequence identical → they must stay identical
    out = Augmentation(vflip=True)(x, torch.Generator().manual_seed(1))
    assert torch.equal(out[:, 0], out[:, 1])
    bright = Augmentation(contrast=0, saturation=0, hue=0, hflip=False)(x, torch.Generator().manual_seed(2))
    ratio = bright / x.clamp_min(1e-6)
    small = x < 0.8  # away from the clamp at 1
    for i in range(4):
        factors = ratio[i][small[i]]
        assert factors.min() >= 0.9 - 1e-5 and factors.max() <= 1.1 + 1e-5
        assert torch.allclose(factors, factors[0], atol=1e-4)  # one brightness factor per sequence


def test_flips_mirror_every_frame() -> None:
    x = _batch()
    out = Augmentation(brightness=0, contrast=0, saturation=0, hue=0, hflip=True)(x, torch.Generator().manual_seed(3))
    for i in range(4):
        assert torch.equal(out[i], x[i]) or torch.equal(out[i], x[i].flip(-1))


def test_parameter_groups_and_batches() -> None:
    config = default_config("mobilenetv3s_lstm3", "pretrain")
    model = build_model(config.arch)
    groups = make_optimizer(model, config).param_groups
    assert [g["lr"] for g in groups] == [config.lr_body, config.lr_head]
    assert all(g["weight_decay"] == 1e-4 for g in groups)
    assert len(groups[1]["params"]) == len(list(model.temporal.head.parameters()))
    batches = epoch_batches(33, 16, np.random.default_rng(0))
    assert [len(b) for b in batches] == [16, 16]  # the last batch of one is dropped
    assert len(set(np.concatenate(batches).tolist())) == 32
