"""Predicted vs true scatter plots (matplotlib, Agg backend: no display needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def scatter(pred: np.ndarray, true: np.ndarray, title: str, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.2, 4.2), dpi=110)
    lo, hi = float(min(np.min(true), np.min(pred), 0)), float(max(np.max(true), np.max(pred), 100))
    ax.plot([lo, hi], [lo, hi], color="0.6", lw=1, ls="--", label="ideal")
    ax.scatter(true, pred, s=7, alpha=0.5, edgecolors="none")
    ax.set(xlabel="true Shore 00", ylabel="predicted Shore 00", xlim=(lo, hi), ylim=(lo, hi))
    ax.set_title(title, fontsize=8)
    ax.set_aspect("equal")
    ax.legend(loc="upper left", frameon=False)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
