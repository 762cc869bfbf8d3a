"""The prior correction: adding log p(y) to a class-balanced model's logits gives back the posterior."""

import numpy as np
import pytest
import torch

from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.predict import decide
from services.mulsa.policy.prior import ClassCountsMissing, class_counts, log_prior, logit_bias
from tests.services.mulsa.policy.synthetic import episode, small_config


def test_log_prior_is_a_smoothed_distribution() -> None:
    prior = log_prior([0, 0, 0, 5681, 0, 251, 1027, 648, 0]).exp()
    assert prior.sum().item() == pytest.approx(1.0, abs=1e-6)
    assert prior[3] > prior[6] > prior[7] > prior[5] > prior[0] > 0  # absent classes: finite, lowest
    assert prior[0] == prior[8]


def test_weight_one_turns_a_balanced_estimate_back_into_the_posterior() -> None:
    counts = np.array([7000, 200, 2800])
    prior = counts / counts.sum()
    posterior = np.array([0.55, 0.05, 0.40])             # what the data say at one input
    balanced = posterior / prior / (posterior / prior).sum()  # what balanced sampling teaches instead
    assert balanced.argmax() == 1                         # the rare class wins uncorrected
    bias = logit_bias({"class_counts": counts.tolist()}, 1.0)
    corrected = torch.softmax(torch.log(torch.as_tensor(balanced, dtype=torch.float32)) + bias, dim=0).numpy()
    np.testing.assert_allclose(corrected, posterior, atol=2e-3)  # Laplace smoothing moves it a little
    assert logit_bias({"class_counts": counts.tolist()}, 0.0) is None


def test_decide_adds_the_bias_before_the_argmax() -> None:
    torch.manual_seed(0)
    config = small_config("mulsa", "pouring")
    model = MulsaPolicy(config).eval()
    sample = episode("pouring", 0, steps=3, labels=[0, 4, 8])[2]
    plain = decide(model, sample)
    target = (plain.label + 1) % config.num_actions
    push = torch.full((config.num_actions,), -50.0)
    push[target] = 0.0
    forced = decide(model, sample, push)
    assert forced.label == target and forced.probabilities[target] > 0.99
    assert sum(forced.probabilities) == pytest.approx(1.0, abs=1e-5)


def test_a_card_without_counts_or_dataset_is_refused(tmp_path) -> None:
    card = {"model": "mulsa", "data": str(tmp_path / "gone"), "config": {"num_actions": 9}}
    with pytest.raises(ClassCountsMissing, match="no class_counts"):
        class_counts(card)
    assert logit_bias(card, 0.0) is None  # the original recipe needs no counts
