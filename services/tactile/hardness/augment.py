"""Training augmentation: colour jitter with one draw per sequence (all its frames alike) and flips.

TactEx: brightness/contrast/saturation 0.1, hue 0.01, horizontal flip p 0.5. Factors come from a
seeded torch.Generator, so a run is repeatable; jitter is applied in a fixed order (b, c, s, h).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torchvision.transforms.v2 import functional as tvf


@dataclass(frozen=True)
class Augmentation:
    brightness: float = 0.1
    contrast: float = 0.1
    saturation: float = 0.1
    hue: float = 0.01
    hflip: bool = True
    vflip: bool = False

    @property
    def mirror_reading(self) -> bool:
        """Read a press as the mean over it and its left-right mirror (`sequences.mirror_mean`): right for a
        model trained on flipped presses, which is meant to treat the two alike."""
        return self.hflip

    def __call__(self, x: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """B×T×3×H×W in [0, 1] → augmented copy; each sequence gets its own draw."""
        b = x.shape[0]
        u = torch.rand(b, 6, generator=generator)  # brightness, contrast, saturation, hue, hflip, vflip
        out = torch.empty_like(x)
        for i in range(b):
            seq = x[i]  # T×3×H×W: torchvision treats T as a batch of images sharing the factors
            if self.brightness:
                seq = tvf.adjust_brightness(seq, 1 + self.brightness * (2 * u[i, 0].item() - 1))
            if self.contrast:
                seq = tvf.adjust_contrast(seq, 1 + self.contrast * (2 * u[i, 1].item() - 1))
            if self.saturation:
                seq = tvf.adjust_saturation(seq, 1 + self.saturation * (2 * u[i, 2].item() - 1))
            if self.hue:
                seq = tvf.adjust_hue(seq, self.hue * (2 * u[i, 3].item() - 1))
            if self.hflip and u[i, 4] < 0.5:
                seq = seq.flip(-1)
            if self.vflip and u[i, 5] < 0.5:
                seq = seq.flip(-2)
            out[i] = seq
        return out
