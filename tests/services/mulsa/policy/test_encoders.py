"""The keypoint head: a spatial softmax returns where a feature is, to a fraction of a cell."""

import torch

from services.mulsa.policy.encoders import SmallCnnKeypointEncoder, SpatialSoftmax


def test_spatial_softmax_returns_the_peak_cell_in_normalised_coordinates() -> None:
    maps = torch.zeros(1, 2, 5, 9)
    maps[0, 0, 2, 7] = 50.0  # row 2 of 5, column 7 of 9
    maps[0, 1, 4, 0] = 50.0
    xy = SpatialSoftmax()(maps)
    assert xy.shape == (1, 4)  # x of every channel, then y of every channel
    torch.testing.assert_close(xy[0], torch.tensor([0.75, -1.0, 0.0, 1.0]), atol=1e-4, rtol=0)


def test_spatial_softmax_resolves_a_shift_smaller_than_a_cell() -> None:
    maps = torch.zeros(2, 1, 4, 4)
    maps[:, 0, 1, 1] = 3.0
    maps[1, 0, 1, 2] = 1.0  # a second, weaker peak pulls the expectation right, by less than a cell
    x = SpatialSoftmax()(maps)[:, 0]
    assert 0 < float(x[1] - x[0]) < 2 / 3


def test_keypoint_encoder_embeds_frames_and_backpropagates() -> None:
    torch.manual_seed(0)
    encoder = SmallCnnKeypointEncoder(in_channels=3, embed_dim=128)
    frames = torch.randn(4, 3, 64, 80, requires_grad=True)
    out = encoder(frames)
    assert out.shape == (4, 128)
    out.sum().backward()
    assert frames.grad is not None and torch.isfinite(frames.grad).all()
    assert encoder.keypoint_maps.weight.grad is not None and encoder.keypoint_maps.weight.grad.abs().sum() > 0
