"""A tiny training run on synthetic samples, and checkpoints that reload bit-identically."""

import json

import pytest
import torch

from services.mulsa.policy.checkpoints import CheckpointError, load_checkpoint, save_checkpoint
from services.mulsa.policy.data import PolicyDataset
from services.mulsa.policy.inputs import observation
from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.train import TrainSettings, accuracy, train_policy
from tests.services.mulsa.policy.synthetic import episode, small_config


def test_a_tiny_run_trains_and_keeps_the_best_validation_epoch() -> None:
    torch.manual_seed(0)
    config = small_config("mulsa", "pouring")
    labels = [0, 4, 8, 0, 4, 8]
    train_set = PolicyDataset(episode("pouring", 0, labels=labels), config, augment=True, seed=0)
    val_set = PolicyDataset(episode("pouring", 2, labels=labels[:4]), config)
    model = MulsaPolicy(config)
    before = {k: v.clone() for k, v in model.state_dict().items()}
    lines: list[str] = []
    result = train_policy(model, train_set, val_set, TrainSettings(epochs=4, batch_size=6, lr=1e-3, max_steps=1),
                          log=lines.append)
    assert len(result.history) == 4 and len(lines) == 4
    assert all(torch.isfinite(torch.tensor(row["train_loss"])) for row in result.history)
    after = result.model.state_dict()
    assert any(not torch.equal(before[k], after[k]) for k in before if k.endswith("weight"))
    assert [round(row["lr"], 8) for row in result.history][:4] == [1e-3, 1e-3, 9e-4, 9e-4]  # StepLR(3, 0.9)
    best = max(result.history, key=lambda row: row["val_accuracy"])
    assert result.best_epoch == best["epoch"] and result.best_val_accuracy == best["val_accuracy"]
    assert accuracy(result.model, val_set) == pytest.approx(result.best_val_accuracy)


def test_checkpoint_reloads_bit_identically(tmp_path) -> None:
    torch.manual_seed(1)
    config = small_config("v_ft", "packing")
    model = MulsaPolicy(config)
    with torch.no_grad():  # move BN statistics off their defaults so they are checked too
        model.train()(observation(episode(steps=1)[0], config))
    model.eval()
    card_path = save_checkpoint(tmp_path / "ckpt", model, seed=7, command="tactex train mulsa --model v_ft",
                                metrics={"val_accuracy": 0.5})
    card = json.loads(card_path.read_text())
    assert (card["model"], card["task"], card["seed"], card["metrics"]) == ("v_ft", "packing", 7, {"val_accuracy": 0.5})
    assert card["command"].startswith("tactex train mulsa")
    loaded, loaded_card = load_checkpoint(tmp_path / "ckpt")
    assert loaded.config == config and loaded_card == card
    original, reloaded = model.state_dict(), loaded.state_dict()
    assert original.keys() == reloaded.keys()
    assert all(torch.equal(original[k], reloaded[k]) for k in original)
    obs = observation(episode(steps=1, seed=3)[0], config)
    with torch.no_grad():
        assert torch.equal(model(obs).logits, loaded(obs).logits)


def test_tampered_weights_are_refused(tmp_path) -> None:
    model = MulsaPolicy(small_config("v"))
    save_checkpoint(tmp_path, model, seed=0, command="test", metrics={})
    weights = tmp_path / "policy.pt"
    data = bytearray(weights.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one flipped byte inside the tensors
    weights.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="hash"):
        load_checkpoint(tmp_path)
    with pytest.raises(CheckpointError, match="card"):
        load_checkpoint(tmp_path / "nothing")


def test_train_run_writes_a_card_that_reloads(tmp_path) -> None:
    from services.mulsa.policy.runs import train_run
    from services.mulsa.policy.train import TrainSettings

    splits = {"train": episode("packing", 0, steps=4, labels=[13, 4, 13, 22]),
              "val": episode("packing", 1, steps=2, labels=[13, 4])}
    metrics = train_run("packing", "v", lambda split: splits[split], tmp_path / "run",
                        settings=TrainSettings(epochs=1, batch_size=4, max_steps=1, seed=3),
                        command="tactex train mulsa --task packing --model v", overrides={"resize": (20, 24),
                                                                                            "crop": (16, 20)},
                        log=lambda _line: None)
    assert (metrics["train_samples"], metrics["val_samples"], metrics["best_epoch"]) == (4, 2, 1)
    model, card = load_checkpoint(tmp_path / "run")
    assert card["seed"] == 3 and card["train_settings"]["epochs"] == 1 and card["profile"] == "cpu"
    assert card["metrics"]["val_accuracy"] == metrics["val_accuracy"]
    assert model.config.resize == (20, 24)
