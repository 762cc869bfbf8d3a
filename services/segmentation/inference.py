"""One frame through the dense segmenter: class map and per-pixel class probabilities."""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional

from services.segmentation.model import UNet


def to_input(rgb: np.ndarray) -> torch.Tensor:
    """H×W×3 uint8 → 1×3×H×W float in [0, 1]."""
    return torch.from_numpy(rgb).permute(2, 0, 1)[None].float().div_(255.0)


@torch.no_grad()
def predict_classes(network: UNet, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Class map and per-pixel probabilities (C×H×W float32) of one frame; pads to the network stride."""
    h, w = rgb.shape[:2]
    stride = network.stride
    ph, pw = -h % stride, -w % stride
    x = to_input(rgb)
    if ph or pw:
        x = functional.pad(x, (0, pw, 0, ph), mode="replicate")
    probs = torch.softmax(network(x)[0, :, :h, :w], dim=0)
    return probs.argmax(0).numpy().astype(np.uint8), probs.numpy()
