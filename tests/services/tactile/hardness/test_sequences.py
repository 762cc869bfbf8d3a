"""Sequence building: difference frames against C1, picks, area resizing, uint8 encoding, tensors."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from services.tactile.hardness.sequences import (
    IMAGENET_MEAN,
    IMAGENET_STD,
    encode_sequence,
    mirror_mean,
    normalize,
    picks_for,
    to_unit_tensor,
    with_mirror,
)


def _press(size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    frames = rng.integers(70, 190, (8, size, size, 3), dtype=np.uint8)
    return rng.integers(0, 256, (size, size, 3), dtype=np.uint8), frames


def test_two_and_four_frame_picks_are_differences_against_c1() -> None:
    reference, frames = _press(16, np.random.default_rng(0))
    for count, picks in ((2, (1, 7)), (4, (1, 3, 5, 7))):
        assert picks_for(count) == picks
        x = encode_sequence(reference, frames, picks, 16)
        assert x.shape == (count, 16, 16, 3) and x.dtype == np.uint8
        expected = np.stack([frames[k].astype(int) - frames[0].astype(int) + 128 for k in picks])
        np.testing.assert_array_equal(x.astype(int), expected)  # |diff| < 128 here: no clipping


def test_differences_are_clipped_into_one_byte() -> None:
    frames = np.zeros((8, 8, 8, 3), np.uint8)
    frames[1] = 255
    frames[0, :4] = 200  # C1's top half
    x = encode_sequence(np.zeros((8, 8, 3), np.uint8), frames, (1, 7), 8)
    assert (x[0, 4:] == 255).all() and (x[0, :4] == 128 + 55).all()  # +255 clipped; +55 kept
    assert (x[1, :4] == 0).all() and (x[1, 4:] == 128).all()  # −200 clipped; 0 stays mid-grey


def test_area_resize_averages_blocks_from_any_sensor_size() -> None:
    rng = np.random.default_rng(1)
    for size in (256, 512):
        reference, frames = _press(size, rng)
        x = encode_sequence(reference, frames, (1, 7), 64)
        assert x.shape == (2, 64, 64, 3)
        block = size // 64
        diff = frames[7].astype(np.float64) - frames[0]
        mean = diff[:block, :block].mean(axis=(0, 1))
        np.testing.assert_allclose(x[1, 0, 0].astype(float), np.clip(np.rint(mean) + 128, 0, 255), atol=1)


def test_unknown_frame_count_is_refused() -> None:
    with pytest.raises(ValueError, match="frames must be one of"):
        picks_for(3)


def test_tensor_layout_and_imagenet_normalisation() -> None:
    batch = np.full((2, 2, 4, 4, 3), 128, np.uint8)
    batch[0, 1, :, :, 2] = 255
    x = to_unit_tensor(batch)
    assert x.shape == (2, 2, 3, 4, 4) and x.dtype == torch.float32
    assert x[0, 1, 2].eq(1.0).all() and torch.allclose(x[1], torch.full_like(x[1], 128 / 255))
    y = normalize(x)
    for c in range(3):
        assert torch.allclose(y[1, 0, c], torch.full((4, 4), (128 / 255 - IMAGENET_MEAN[c]) / IMAGENET_STD[c]))


def test_mirror_mean_averages_each_press_with_its_own_mirror() -> None:
    x = torch.randn(3, 2, 3, 4, 5)
    paired = with_mirror(x)
    assert paired.shape == (6, 2, 3, 4, 5) and torch.equal(paired[4], x[1].flip(-1))

    def f(t: torch.Tensor) -> torch.Tensor:  # not mirror-symmetric: weights the image's left columns more
        return (t * torch.arange(5.0, 0.0, -1.0)).sum(dim=(1, 2, 3, 4))

    expected = (f(x) + f(x.flip(-1))) / 2
    assert torch.allclose(mirror_mean(f(paired)), expected)
    draws = torch.stack([f(paired), 2 * f(paired)])  # samples × 2B (MC draws) → samples × B
    assert torch.allclose(mirror_mean(draws), torch.stack([expected, 2 * expected]))
