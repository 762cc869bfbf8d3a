"""The shipped CPU-default policy: what the service loads by default, with its card, reloading exactly."""

from __future__ import annotations


def test_the_shipped_policy_is_the_service_default_and_reloads_bit_identically() -> None:
    import torch

    from services.mulsa.policy.checkpoints import load_checkpoint
    from services.mulsa.settings import MulsaSettings

    folder = MulsaSettings().model_dir
    first, card = load_checkpoint(folder)
    second, _ = load_checkpoint(folder)
    assert (card["model"], card["task"], card["profile"]) == ("mulsa", "packing", "cpu")
    assert set(card["closed_loop"]["success"]) == {"hard_slanted", "soft_slanted", "back_flat", "left_flat"}
    assert card["reproduce"] and card["dataset_card"]["counts"]["episodes"] == 80
    for (name, a), (_, b) in zip(first.state_dict().items(), second.state_dict().items(), strict=True):
        assert torch.equal(a, b), name
