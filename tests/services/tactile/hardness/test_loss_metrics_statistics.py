"""The anti-collapse loss, the regression scores and the fruit statistics against scipy / by hand."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import torch
from scipy.stats import spearmanr

from services.tactile.hardness.loss import anti_collapse_loss
from services.tactile.hardness.metrics import r2, rmse, scores, spearman
from services.tactile.hardness.statistics import fruit_rank_tests, holm, rank_sum_greater


def test_loss_value_on_known_inputs() -> None:
    pred, target = torch.tensor([10.0, 20.0, 30.0]), torch.tensor([12.0, 18.0, 33.0])
    mse = (4 + 4 + 9) / 3
    var = 100.0  # unbiased variance of 10, 20, 30
    assert float(anti_collapse_loss(pred, target)) == pytest.approx(mse + 4 / (var + 1e-6))


def test_loss_penalty_is_capped_at_1000_when_predictions_collapse() -> None:
    pred, target = torch.full((4,), 50.0), torch.tensor([40.0, 50.0, 60.0, 50.0])
    assert float(anti_collapse_loss(pred, target)) == pytest.approx(50.0 + 4 * 1000)
    nearly = torch.tensor([50.0, 50.01, 50.0, 50.01])  # Var ≈ 3.3e-5 → 1/Var ≈ 3e4, capped
    assert float(anti_collapse_loss(nearly, target)) - float(torch.mean((nearly - target) ** 2)) == pytest.approx(4000)


def test_loss_pushes_collapsed_predictions_apart() -> None:
    pred = torch.tensor([50.0, 50.5, 49.5], requires_grad=True)
    anti_collapse_loss(pred, torch.full((3,), 50.0)).backward()
    assert pred.grad is not None and pred.grad[1] < 0 < pred.grad[2]  # gradient descent spreads them


def test_loss_needs_a_batch_of_two() -> None:
    with pytest.raises(ValueError, match="≥ 2"):
        anti_collapse_loss(torch.tensor([1.0]), torch.tensor([1.0]))


def test_regression_scores() -> None:
    true = np.array([20.0, 40.0, 60.0, 80.0])
    pred = np.array([22.0, 38.0, 63.0, 77.0])
    assert rmse(pred, true) == pytest.approx(np.sqrt((4 + 4 + 9 + 9) / 4))
    assert r2(pred, true) == pytest.approx(1 - 26 / 2000)
    assert r2(np.full(4, 50.0), true) == pytest.approx(0.0)
    assert scores(pred, true)["n"] == 4


def test_spearman_matches_scipy_with_ties() -> None:
    rng = np.random.default_rng(0)
    a, b = rng.integers(0, 6, 40).astype(float), rng.normal(size=40)
    b[:5] = b[5]  # ties in both
    assert spearman(a, b) == pytest.approx(spearmanr(a, b).statistic, abs=1e-12)
    assert np.isnan(spearman(np.ones(5), np.arange(5.0)))


def test_rank_sum_one_sided_against_brute_force() -> None:
    harder, softer = np.array([7.0, 9.0, 6.5, 8.0]), np.array([5.0, 6.0, 7.5, 4.0])
    u, p = rank_sum_greater(harder, softer)
    assert u == sum(h > s for h in harder for s in softer)  # 14 of 16 pairs
    pooled = np.concatenate([harder, softer])
    us = [sum(pooled[i] > pooled[j] for i in group for j in set(range(8)) - set(group))
          for group in itertools.combinations(range(8), 4)]  # exact permutation distribution
    assert p == pytest.approx(np.mean(np.array(us) >= u))
    assert rank_sum_greater(softer, harder)[1] > 0.5  # the other direction is not significant


def test_holm_step_down() -> None:
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm([0.5, 0.001]) == pytest.approx([0.5, 0.002])
    assert holm([0.6, 0.7]) == pytest.approx([1.0, 1.0])


def test_fruit_rank_tests_pairs_trios_and_direction() -> None:
    rng = np.random.default_rng(2)
    preds = {("mango", "unripe"): rng.normal(80, 2, 20), ("mango", "ripe"): rng.normal(70, 2, 20),
             ("banana", "unripe"): rng.normal(80, 2, 20), ("banana", "ripe"): rng.normal(70, 2, 20),
             ("banana", "overripe"): rng.normal(60, 2, 20),
             ("lime", "unripe"): rng.normal(60, 2, 20), ("lime", "ripe"): rng.normal(70, 2, 20)}
    out = fruit_rank_tests(preds)
    assert set(out) == {"mango", "banana", "lime"}  # tomato and avocado have no data
    assert len(out["mango"]["comparisons"]) == 1 and len(out["banana"]["comparisons"]) == 3
    assert all(c["significant"] for c in out["mango"]["comparisons"] + out["banana"]["comparisons"])
    assert not out["lime"]["comparisons"][0]["significant"]  # the riper lime predicts harder: wrong way
    trio = out["banana"]["comparisons"]
    assert [c["p"] for c in trio] == pytest.approx(holm([c["p_raw"] for c in trio]))
    assert out["mango"]["stages"][0]["median"] == pytest.approx(np.median(preds[("mango", "unripe")]))
