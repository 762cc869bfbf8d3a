"""TactEx's anti-collapse loss: MSE + 4 · min(1 / (Var(pred) + 1e-6), 1000)."""

from __future__ import annotations

import torch

VARIANCE_WEIGHT = 4.0
PENALTY_CAP = 1000.0


def anti_collapse_loss(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Both in Shore 00 units (the penalty's scale assumes them: Var of a healthy batch is ~10²–10³, so
    the term only bites when predictions collapse to a constant). Var is the unbiased batch variance."""
    if pred.shape != target.shape or pred.ndim != 1 or pred.shape[0] < 2:
        raise ValueError(f"pred and target must be equal 1-D batches of ≥ 2, got {tuple(pred.shape)}, "
                         f"{tuple(target.shape)}")
    mse = torch.mean((pred - target) ** 2)
    penalty = torch.clamp(1.0 / (pred.var() + 1e-6), max=PENALTY_CAP)
    return mse + VARIANCE_WEIGHT * penalty
