"""Undo class-balanced sampling when deciding (logit adjustment; Menon et al., ICLR 2021).

MULSA trains on inverse class-frequency draws, so its softmax estimates p(y | x) / p(y), up to a constant:
every rare action is over-predicted by the factor its training frequency was raised. For a pour that is
the retraction (3 % of the steps), which then fires grams early. Adding `weight · log p(y)` to the
logits, with p(y) the training split's class frequencies, gives back the posterior at weight 1; weight 0
is the original recipe (`docs/results/mulsa_prior_<task>.md` measures both).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from services.mulsa.policy.checkpoints import CheckpointError


class ClassCountsMissing(CheckpointError):
    """A prior correction was asked for a policy whose card has no class counts and whose dataset is gone."""


def log_prior(counts: np.ndarray | list[int]) -> torch.Tensor:
    """log p(y) of the class COUNTS, Laplace-smoothed so an absent class gets a finite, very low prior."""
    counts = np.asarray(counts, dtype=np.float64)
    return torch.as_tensor(np.log((counts + 1.0) / (counts.sum() + counts.size)), dtype=torch.float32)


def class_counts(card: dict[str, Any]) -> np.ndarray:
    """The training split's class counts: the card's `class_counts` (written by training), or, for cards
    written before those were recorded, counted from the training split of the dataset the card names."""
    if card.get("class_counts") is not None:
        return np.asarray(card["class_counts"], dtype=np.int64)
    data = card.get("data")
    if not data or not Path(data).is_dir():
        raise ClassCountsMissing(f"the {card.get('model')} card has no class_counts and its dataset {data!r} "
                                 "is not here; retrain it, or set the prior correction to 0")
    from services.mulsa.datasets.samples import split_actions

    return np.bincount(split_actions(Path(data), "train"), minlength=card["config"]["num_actions"])


def logit_bias(card: dict[str, Any], weight: float) -> torch.Tensor | None:
    """What `decide` adds to the logits for prior-correction WEIGHT (None at 0: the original recipe)."""
    if weight == 0:
        return None
    return weight * log_prior(class_counts(card))
