"""Several trained policies deciding as one: the mean of their class probabilities.

Two training runs of one recipe can fail different bases closed loop (e.g. two seeds of the 240-episode
wrist recipe, services/mulsa/README.md), each by a step too many near contact. Averaging their
probabilities is the standard way to cut such run-to-run variance; that pair failed 9 of 240 packing
episodes where its better member alone failed 11, on other bases (same README). Each member builds its own inputs
from the shared sample and keeps its own prior correction; the primary policy (the first) supplies the
attention shares. Members must act in the primary's action space on the same history.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import torch

from services.mulsa.policy.checkpoints import CheckpointError, load_checkpoint
from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.prior import logit_bias

SHARED_FIELDS = ("task", "num_actions", "mic", "frames")  # what the service's one history and arm step assume


class EnsembleMismatch(CheckpointError):
    """A member that cannot decide beside the primary policy: another task, action set, microphone or
    history length, or a sense the primary does not subscribe to."""


@dataclass(frozen=True)
class Member:
    model: MulsaPolicy
    logit_bias: torch.Tensor | None = None  # services.mulsa.policy.prior.logit_bias
    weights_sha256: str = ""


def check_member(primary: PolicyConfig, member: PolicyConfig, name: str) -> None:
    differ = [f"{f} {getattr(member, f)!r} (primary {getattr(primary, f)!r})" for f in SHARED_FIELDS
              if getattr(primary, f) != getattr(member, f)]
    unseen = [m for m in member.modalities if m not in primary.modalities]
    if unseen:
        differ.append(f"modalities {unseen} the primary does not read")
    if differ:
        raise EnsembleMismatch(f"ensemble member {name} differs from the primary policy: {'; '.join(differ)}")


def load_members(primary: PolicyConfig, folders: Sequence[Path | str], prior_correction: float) -> list[Member]:
    """The checkpoints in FOLDERS as members beside PRIMARY, each with its own prior correction."""
    members = []
    for folder in folders:
        model, card = load_checkpoint(folder)
        check_member(primary, model.config, str(folder))
        members.append(Member(model, logit_bias(card, prior_correction), card["weights_sha256"]))
    return members
