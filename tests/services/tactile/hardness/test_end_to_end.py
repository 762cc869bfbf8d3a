"""Tiny end-to-end run through the CLI: pretrain (twice: deterministic), fine-tune, evaluate everything."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from services.cli.main import app
from services.tactile.datasets import DatasetIndex
from services.tactile.hardness.checkpoint import read_card

pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]


def _run(args: list[str]) -> dict:
    result = CliRunner().invoke(app, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.output.strip().splitlines()[-1])


def test_train_then_eval_on_tiny_datasets(tiny_datasets: dict[str, Path], tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # var/cache and docs/results land in tmp_path
    pre, fine = tiny_datasets["hardness-pretrain"], tiny_datasets["hardness-finetune"]
    common = ["--epochs", "2", "--input-size", "48", "--batch-size", "4", "--seed", "3"]
    _run(["train", "hardness", "--stage", "pretrain", "--data", str(pre), "--out", "a", *common])
    _run(["train", "hardness", "--stage", "pretrain", "--data", str(pre), "--out", "b", *common])
    a, b = torch.load("a/weights.pt", weights_only=True), torch.load("b/weights.pt", weights_only=True)
    assert all(torch.equal(a[k], b[k]) for k in a)  # seeded and deterministic on CPU
    assert len(list(Path("var/cache/hardness").glob("hardness-pretrain-*.npy"))) == 1  # encoded once

    out = _run(["train", "hardness", "--stage", "finetune", "--data", str(fine), "--init", "a", "--out", "final",
                "--epochs", "1", "--batch-size", "4", "--rehearsal", "1"])
    card = read_card("final")
    # rehearsal replays as many pretraining presses (train split of the init's data) as there are fine-tuning ones
    pre_train = len(DatasetIndex(pre).split("train"))
    assert card["config"]["rehearsal"] == 1.0 and card["rehearsal"]["name"] == "hardness-pretrain"
    assert card["rehearsal"]["presses"] == min(pre_train, card["train_presses"]) > 0
    assert out["out"] == "final" and card["config"]["input_size"] == 48 and card["init"]["path"] == "a"
    assert card["data"]["name"] == "hardness-finetune" and card["stage"] == "finetune" and card["command"]
    assert len(card["history"]) == 1 and {"train_loss", "val_loss", "lr_body", "lr_head"} <= set(card["history"][0])

    _run(["eval", "hardness", "--model", "final", "--pretrained", "a", "--pretrain-data", str(pre),
          "--finetune-data", str(fine), "--unseen-data", str(tiny_datasets["hardness-unseen-shapes"]),
          "--fruit-data", "no-such-folder", "--arm-data", "no-arm-folder", "--loo-epochs", "1"])
    results = json.loads(Path("docs/results/hardness.json").read_text())
    entry = results["models"]["final"]
    assert entry["scale"] == "CPU default"
    # its last stage was on the fine-tuning objects: no arm stage of its own for loo_arm to start from
    assert entry["skipped"] == ["loo_arm: no arm presses to fine-tune on first (the model's last stage was not on"
                                " them; pass --loo-arm-data)", "fruit: no dataset at no-such-folder",
                                "arm: no dataset at no-arm-folder"]
    loo = entry["stages"]["finetune_loo"]
    assert len(loo["per_object"]) == 7 and loo["n"] == 7 and np.isfinite(loo["rmse"])
    assert loo["rehearsal"] == 1.0  # LOO fine-tunes by the model's own recipe
    assert entry["stages"]["unseen_shapes"]["n"] == 3 and "rmse" in entry["stages"]["pretrain"]
    assert Path("docs/results", loo["plot"]).stat().st_size > 1000
    table = Path("docs/results/hardness.md").read_text()
    assert "| final | CPU default |" in table and "Leave-one-object-out: final" in table


def test_fine_tune_again_on_the_rigs_arm_presses(tiny_datasets: dict[str, Path], tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """The rig stage: a fine-tuned model fine-tuned again on arm presses, rehearsing its own fine-tuning data;
    its card and the results name both runs, and the arm test split is scored."""
    from services.tactile.datasets import generate

    monkeypatch.chdir(tmp_path)
    arm = generate("hardness-arm", tmp_path / "arm", n=8, progress=False).out  # 6 train, 1 val, 1 test
    pre, fine = tiny_datasets["hardness-pretrain"], tiny_datasets["hardness-finetune"]
    common = ["--epochs", "1", "--input-size", "48", "--batch-size", "4"]
    _run(["train", "hardness", "--stage", "pretrain", "--data", str(pre), "--out", "pre", *common])
    _run(["train", "hardness", "--stage", "finetune", "--data", str(fine), "--init", "pre", "--out", "fine", *common])
    _run(["train", "hardness", "--stage", "finetune", "--data", str(arm), "--init", "fine", "--out", "rig", *common,
          "--rehearsal", "1", "--jitter", "0"])
    card = read_card("rig")
    assert card["data"]["name"] == "hardness-arm" and card["rehearsal"]["name"] == "hardness-finetune"
    # the rig stage reads the sensor it trains on: no colour jitter, flips kept (the card, and loo_arm, say so)
    assert card["config"]["augmentation"] == {"brightness": 0.0, "contrast": 0.0, "saturation": 0.0, "hue": 0.0,
                                              "hflip": True, "vflip": False}
    assert read_card("fine")["config"]["augmentation"]["contrast"] == 0.1  # TactEx's jitter by default
    # two datasets at once: both sets' fired train-split presses
    _run(["train", "hardness", "--stage", "finetune", "--data", str(arm), "--data", str(fine), "--init", "fine",
          "--out", "both", *common, "--rehearsal", "0"])
    both = read_card("both")
    assert both["data"]["name"] == "hardness-arm + hardness-finetune" and len(both["data"]["parts"]) == 2
    fired_train = [r for root in (arm, fine) for r in DatasetIndex(root) if r.split != "val" and r.contact_fired]
    assert both["train_presses"] == len(fired_train) > card["train_presses"]
    _run(["eval", "hardness", "--model", "rig", "--pretrained", "pre", "--stages", "arm", "--arm-data", str(arm)])
    entry = json.loads(Path("docs/results/hardness.json").read_text())["models"]["rig"]
    assert entry["stages"]["arm_test"]["n"] == 1 and entry["skipped"] == []
    assert list(entry["training_data"]) == ["pretrain", "finetune", "finetune on hardness-arm"]
    assert "### Rig arm presses" in Path("docs/results/hardness.md").read_text()

    # LOO after the arm stage: the pretrained checkpoint fine-tuned on rig's own arm presses by its recipe, then
    # the 7 folds from there, each rehearsing the arm presses
    _run(["eval", "hardness", "--model", "rig", "--pretrained", "pre", "--stages", "loo_arm", "--finetune-data",
          str(fine), "--loo-epochs", "1"])
    loo = json.loads(Path("docs/results/hardness.json").read_text())["models"]["rig"]["stages"]["finetune_loo_arm"]
    assert len(loo["per_object"]) == 7 and np.isfinite(loo["rmse"]) and loo["rehearsal"] == 2.0
    assert loo["stage"]["data"] == "hardness-arm" and loo["stage"]["train_presses"] == card["train_presses"]
    assert loo["stage"]["epochs"] == 1 and loo["stage"]["rehearsal"] == 1.0
    table = Path("docs/results/hardness.md").read_text()
    assert "Leave-one-object-out after arm presses: rig" in table
    # rows accumulate over commands: the stages each scored are listed with it (in process both read alike)
    assert "- rig arm_test, finetune_loo_arm: `" in table
