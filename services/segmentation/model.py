"""A small U-Net: per-pixel class (background + produce kinds) at full image resolution.

Chosen over LR-ASPP MobileNetV3 (stride-8 logits) because rig objects are small (a strawberry is ~20 px
across at 640×480) and the centroid needs sharp mask edges. To stay inside the CPU budget the network
runs at quarter resolution without losing pixels: the input is folded 4×4 → 48 channels (pixel unshuffle)
and the head predicts 4×4 sub-pixel logits that are unfolded again (pixel shuffle), so every output
pixel still has its own logit. Channels are in the model card, so a wider configuration loads the same way.

With `depth` the input has a fourth plane, the encoded depth (`inference.depth_plane`): kinds of one colour
(a ripe tomato and an apple, an unripe tomato and a pear) differ in size, which depth shows and colour does not.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from torch import nn


@dataclass(frozen=True)
class UNetConfig:
    classes: int
    widths: tuple[int, ...] = (48, 64, 96, 128)
    fold: int = 4  # pixel-unshuffle factor at the input (and shuffle at the output)
    depth: bool = False  # RGB-D input (4 planes) rather than RGB

    @property
    def in_planes(self) -> int:
        return 4 if self.depth else 3

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> UNetConfig:
        return cls(classes=int(data["classes"]), widths=tuple(int(w) for w in data["widths"]), fold=int(data["fold"]),
                   depth=bool(data.get("depth", False)))  # cards before RGB-D models have no "depth"


def _block(c_in: int, c_out: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, 3, padding=1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU(inplace=True),
        nn.Conv2d(c_out, c_out, 3, padding=1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU(inplace=True))


class UNet(nn.Module):
    """Input N×3×H×W in [0, 1] (N×4×H×W with the depth plane; H, W multiples of `stride`); output
    N×classes×H×W logits."""

    def __init__(self, config: UNetConfig) -> None:
        super().__init__()
        self.config = config
        widths = config.widths
        fold = config.fold
        self.unfold_input, self.fold_output = nn.PixelUnshuffle(fold), nn.PixelShuffle(fold)
        self.down = nn.ModuleList([_block(config.in_planes * fold * fold, widths[0])] +
                                  [_block(widths[i - 1], widths[i]) for i in range(1, len(widths))])
        self.up = nn.ModuleList([nn.ConvTranspose2d(widths[i], widths[i - 1], 2, stride=2)
                                 for i in range(len(widths) - 1, 0, -1)])
        self.merge = nn.ModuleList([_block(2 * widths[i - 1], widths[i - 1]) for i in range(len(widths) - 1, 0, -1)])
        self.head = nn.Conv2d(widths[0], config.classes * fold * fold, 1)
        self.pool = nn.MaxPool2d(2)

    @property
    def stride(self) -> int:
        return self.config.fold * 2 ** (len(self.config.widths) - 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.unfold_input(x)
        skips = []
        for i, block in enumerate(self.down):
            x = block(x if i == 0 else self.pool(x))
            skips.append(x)
        for up, merge, skip in zip(self.up, self.merge, reversed(skips[:-1]), strict=True):
            x = merge(torch.cat([up(x), skip], dim=1))
        return self.fold_output(self.head(x))


def with_depth_input(rgb_state: dict[str, torch.Tensor], config: UNetConfig) -> dict[str, torch.Tensor]:
    """An RGB model's weights for the RGB-D network of `config`: the first convolution gains zero weights for the
    depth plane's folded channels (pixel unshuffle keeps each input plane's channels together, RGB's first), so
    the RGB-D network starts out computing exactly what the RGB one did."""
    state = dict(rgb_state)
    key = "down.0.0.weight"
    weight = state[key]
    extra = config.fold * config.fold * (config.in_planes - 3)
    state[key] = torch.cat([weight, weight.new_zeros(weight.shape[0], extra, *weight.shape[2:])], dim=1)
    return state
