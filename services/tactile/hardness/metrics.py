"""Regression scores of Table 2: RMSE, R² and Spearman's ρ."""

from __future__ import annotations

import numpy as np
from scipy.stats import rankdata


def rmse(pred: np.ndarray, true: np.ndarray) -> float:
    return float(np.sqrt(np.mean((np.asarray(pred, float) - np.asarray(true, float)) ** 2)))


def r2(pred: np.ndarray, true: np.ndarray) -> float:
    """Coefficient of determination 1 − SS_res/SS_tot (negative when worse than the mean)."""
    pred, true = np.asarray(pred, float), np.asarray(true, float)
    total = np.sum((true - true.mean()) ** 2)
    return float(1 - np.sum((true - pred) ** 2) / total) if total > 0 else float("nan")


def spearman(pred: np.ndarray, true: np.ndarray) -> float:
    """Pearson correlation of the average ranks (ties share their mean rank); NaN if either is constant."""
    a, b = rankdata(pred), rankdata(true)
    a, b = a - a.mean(), b - b.mean()
    denom = np.sqrt(np.sum(a * a) * np.sum(b * b))
    return float(np.sum(a * b) / denom) if denom > 0 else float("nan")


def scores(pred: np.ndarray, true: np.ndarray) -> dict[str, float]:
    if len(true) < 2:
        return {"rmse": rmse(pred, true) if len(true) else float("nan"), "r2": float("nan"),
                "spearman": float("nan"), "n": int(len(true))}
    return {"rmse": rmse(pred, true), "r2": r2(pred, true), "spearman": spearman(pred, true), "n": int(len(true))}
