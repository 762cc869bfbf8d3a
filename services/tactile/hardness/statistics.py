"""Fruit rank test (TactEx Table 3): one-sided Wilcoxon rank-sum that the less ripe fruit is harder,
Holm-corrected within a trio, with medians and interquartile ranges."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import mannwhitneyu

# kind → stages from hardest to softest; pairs are one comparison, trios three (Holm within the kind)
FRUIT_STAGES: dict[str, tuple[str, ...]] = {
    "mango": ("unripe", "ripe"), "lime": ("unripe", "ripe"), "tomato": ("unripe", "ripe"),
    "banana": ("unripe", "ripe", "overripe"), "avocado": ("unripe", "ripe", "overripe"),
}
ALPHA = 0.01


def rank_sum_greater(harder: np.ndarray, softer: np.ndarray) -> tuple[float, float]:
    """(U of `harder`, one-sided p) for H1: `harder` tends to be larger (Mann–Whitney U = Wilcoxon rank-sum)."""
    result = mannwhitneyu(np.asarray(harder, float), np.asarray(softer, float), alternative="greater")
    return float(result.statistic), float(result.pvalue)


def holm(p_values: list[float]) -> list[float]:
    """Holm–Bonferroni adjusted p-values (step-down, monotone, capped at 1), in the input order."""
    m = len(p_values)
    order = np.argsort(p_values, kind="stable")
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted.tolist()


@dataclass(frozen=True)
class GroupSummary:
    stage: str
    n: int
    median: float
    q25: float
    q75: float


@dataclass(frozen=True)
class Comparison:
    kind: str
    harder: str
    softer: str
    u: float
    p: float  # Holm-adjusted within the kind (equal to the raw p for pairs)
    p_raw: float

    @property
    def significant(self) -> bool:
        return self.p < ALPHA


def summarize(stage: str, values: np.ndarray) -> GroupSummary:
    q25, median, q75 = np.percentile(values, [25, 50, 75])
    return GroupSummary(stage, len(values), float(median), float(q25), float(q75))


def fruit_rank_tests(predictions: dict[tuple[str, str], np.ndarray]) -> dict[str, dict]:
    """predictions[(kind, stage)] → per kind: stage summaries and comparisons (harder stage first)."""
    out: dict[str, dict] = {}
    for kind, stages in FRUIT_STAGES.items():
        present = [s for s in stages if len(predictions.get((kind, s), ())) > 0]
        if len(present) < 2:
            continue
        pairs = [(a, b) for i, a in enumerate(present) for b in present[i + 1:]]
        raw = [rank_sum_greater(predictions[(kind, a)], predictions[(kind, b)]) for a, b in pairs]
        adjusted = holm([p for _, p in raw])
        out[kind] = {
            "stages": [asdict(summarize(s, predictions[(kind, s)])) for s in present],
            "comparisons": [asdict(Comparison(kind, a, b, u, p_adj, p)) | {"significant": p_adj < ALPHA}
                            for (a, b), (u, p), p_adj in zip(pairs, raw, adjusted, strict=True)],
        }
    return out
