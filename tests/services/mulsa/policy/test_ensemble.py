"""Ensembles: several policies decide as one by the mean of their class probabilities."""

import pytest
import torch

from services.mulsa.policy.checkpoints import save_checkpoint
from services.mulsa.policy.ensemble import EnsembleMismatch, Member, check_member, load_members
from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.predict import decide
from tests.services.mulsa.policy.synthetic import episode, small_config


def _policy(seed: int, model: str = "mulsa", task: str = "pouring") -> MulsaPolicy:
    torch.manual_seed(seed)
    return MulsaPolicy(small_config(model, task)).eval()


def test_the_decision_is_the_argmax_of_the_mean_probabilities() -> None:
    first, second = _policy(0), _policy(1)
    sample = episode("pouring", 0, steps=3, labels=[0, 4, 8])[2]
    a, b = decide(first, sample), decide(second, sample)
    joint = decide(first, sample, members=[Member(second)])
    mean = (torch.tensor(a.probabilities) + torch.tensor(b.probabilities)) / 2
    torch.testing.assert_close(torch.tensor(joint.probabilities), mean)
    assert joint.label == int(mean.argmax())
    assert joint.attention == a.attention  # the primary's attention shares


def test_each_member_keeps_its_own_prior_correction() -> None:
    first, second = _policy(0), _policy(1)
    sample = episode("pouring", 0, steps=3, labels=[0, 4, 8])[2]
    push = torch.full((first.config.num_actions,), -50.0)
    push[3] = 0.0
    joint = decide(first, sample, members=[Member(second, push)])
    assert joint.probabilities[3] > 0.5  # the member's vote alone goes to class 3
    assert sum(joint.probabilities) == pytest.approx(1.0, abs=1e-5)


def test_members_of_another_task_or_sense_are_refused() -> None:
    packing = small_config("mulsa", "packing")
    with pytest.raises(EnsembleMismatch, match="task 'pouring'"):
        check_member(packing, small_config("mulsa", "pouring"), "pour")
    with pytest.raises(EnsembleMismatch, match="modalities"):
        check_member(small_config("v", "packing"), packing, "mulsa")
    check_member(packing, small_config("v", "packing"), "v")  # fewer senses are fine: the primary reads them


def test_load_members_reads_checkpoints_with_their_cards(tmp_path) -> None:
    second = _policy(1)
    save_checkpoint(tmp_path / "b", second, seed=1, command="test", metrics={},
                    extra={"class_counts": [1] * second.config.num_actions})
    (member,) = load_members(_policy(0).config, [tmp_path / "b"], prior_correction=1.0)
    assert member.logit_bias is not None and len(member.weights_sha256) == 64
    for name, value in second.state_dict().items():
        assert torch.equal(member.model.state_dict()[name], value), name
