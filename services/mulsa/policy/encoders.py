"""Per-token encoders: images/spectrograms → 128-D embeddings, and the force-torque stack → one embedding.

Image encoders take CoordConv input (two extra channels holding the pixel's normalised x and y), as
MULSA's first conv does; the paper encoder is a ResNet-18 whose first conv is 7×7 stride 1.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import nn
from torchvision.models import resnet18


class CoordConv2d(nn.Module):
    """A conv over the input plus two coordinate channels in [-1, 1] (Liu et al. 2018)."""

    def __init__(self, in_channels: int, out_channels: int, kernel_size: int, stride: int = 1,
                 padding: int = 0, bias: bool = True) -> None:
        super().__init__()
        self.conv = nn.Conv2d(in_channels + 2, out_channels, kernel_size, stride=stride, padding=padding, bias=bias)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, _, h, w = x.shape
        ys = torch.linspace(-1, 1, h, device=x.device, dtype=x.dtype).view(1, 1, h, 1).expand(b, 1, h, w)
        xs = torch.linspace(-1, 1, w, device=x.device, dtype=x.dtype).view(1, 1, 1, w).expand(b, 1, h, w)
        return self.conv(torch.cat([x, xs, ys], dim=1))


class ResNet18Encoder(nn.Module):
    """The paper encoder: ResNet-18, CoordConv 7×7 stride-1 stem, layer4 → global average pool → 512→D."""

    def __init__(self, in_channels: int, embed_dim: int) -> None:
        super().__init__()
        net = resnet18(weights=None)
        net.conv1 = CoordConv2d(in_channels, 64, kernel_size=7, stride=1, padding=3, bias=False)
        self.trunk = nn.Sequential(net.conv1, net.bn1, net.relu, net.maxpool, net.layer1, net.layer2, net.layer3,
                                   net.layer4, nn.AdaptiveAvgPool2d(1), nn.Flatten())
        self.project = nn.Linear(512, embed_dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.project(self.trunk(x))


def _conv_blocks(in_channels: int, width: int, strides: tuple[int, ...]) -> list[nn.Module]:
    """3×3 conv/BN/ReLU blocks of `width` channels, one per stride; the first conv is a CoordConv."""
    blocks: list[nn.Module] = []
    for i, stride in enumerate(strides):
        conv = (CoordConv2d(in_channels, width, 3, stride=stride, padding=1, bias=False) if i == 0
                else nn.Conv2d(width, width, 3, stride=stride, padding=1, bias=False))
        blocks += [conv, nn.BatchNorm2d(width), nn.ReLU(inplace=True)]
    return blocks


class SmallCnnEncoder(nn.Module):
    """The CPU default: four 3×3 stride-2 conv/BN/ReLU blocks (CoordConv first) → average pool → D."""

    def __init__(self, in_channels: int, embed_dim: int, width: int = 32) -> None:
        super().__init__()
        self.trunk = nn.Sequential(*_conv_blocks(in_channels, width, (2, 2, 2, 2)), nn.AdaptiveAvgPool2d(1),
                                   nn.Flatten())
        self.project = nn.Linear(width, embed_dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.project(self.trunk(x))


class SpatialSoftmax(nn.Module):
    """Per channel, the expected (x, y) of its softmax over the feature map in [-1, 1] (Levine et al. 2016):
    where a feature is, to a fraction of a cell, which global average pooling throws away."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, c, h, w = x.shape
        weights = torch.softmax(x.flatten(2), dim=-1).view(b, c, h, w)
        ys = torch.linspace(-1, 1, h, device=x.device, dtype=x.dtype)
        xs = torch.linspace(-1, 1, w, device=x.device, dtype=x.dtype)
        return torch.cat([(weights.sum(2) * xs).sum(-1), (weights.sum(3) * ys).sum(-1)], dim=1)  # (B, 2C)


class SmallCnnKeypointEncoder(nn.Module):
    """The CPU encoder with a keypoint head: the first three `SmallCnnEncoder` blocks (1/8 resolution), a
    stride-1 block, then the average-pooled features (appearance) beside a spatial softmax over `keypoints`
    maps (positions) → D. For aligning a peg to a fraction of a pixel, which the pooled 32 features of
    `cnn4` do not resolve (services/mulsa/README.md, "The peg's alignment")."""

    def __init__(self, in_channels: int, embed_dim: int, width: int = 32, keypoints: int = 32) -> None:
        super().__init__()
        self.trunk = nn.Sequential(*_conv_blocks(in_channels, width, (2, 2, 2, 1)))
        self.pool = nn.Sequential(nn.AdaptiveAvgPool2d(1), nn.Flatten())
        self.keypoint_maps = nn.Conv2d(width, keypoints, 1)
        self.keypoints = SpatialSoftmax()
        self.project = nn.Linear(width + 2 * keypoints, embed_dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        features = self.trunk(x)
        return self.project(torch.cat([self.pool(features), self.keypoints(self.keypoint_maps(features))], dim=1))


class ForceTorqueEncoder(nn.Module):
    """6×7 joint torques (time × joint) → four 1-D convs over time (16, 32, 64, 64) → one D embedding."""

    def __init__(self, joints: int = 7, steps: int = 6, embed_dim: int = 128) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        channels = [joints, 16, 32, 64, 64]
        for c_in, c_out in zip(channels[:-1], channels[1:], strict=True):
            layers += [nn.Conv1d(c_in, c_out, 3, padding=1), nn.ReLU(inplace=True)]
        self.convs = nn.Sequential(*layers, nn.Flatten())
        self.project = nn.Linear(64 * steps, embed_dim)

    def forward(self, torques: torch.Tensor) -> torch.Tensor:
        return self.project(self.convs(torques.transpose(1, 2)))  # (B, steps, joints) → (B, joints, steps)


ImageEncoderFactory = Callable[[int, int, int], nn.Module]  # (in_channels, embed_dim, width) → module

ENCODERS: dict[str, ImageEncoderFactory] = {
    "resnet18": lambda in_channels, embed_dim, _width: ResNet18Encoder(in_channels, embed_dim),
    "cnn4": lambda in_channels, embed_dim, width: SmallCnnEncoder(in_channels, embed_dim, width),
    "cnn4_keypoints": lambda in_channels, embed_dim, width: SmallCnnKeypointEncoder(in_channels, embed_dim, width),
}


def image_encoder(name: str, in_channels: int, embed_dim: int, width: int) -> nn.Module:
    try:
        factory = ENCODERS[name]
    except KeyError:
        raise ValueError(f"unknown encoder {name!r}; expected one of {sorted(ENCODERS)}") from None
    return factory(in_channels, embed_dim, width)
