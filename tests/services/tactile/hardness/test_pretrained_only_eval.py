"""`evaluate_model` on a pretrained-only checkpoint (a paper architecture run at reduced scale): the
stages that need only the pretrained weights run, the fine-tuned-model ones are skipped, the row is
labelled "reduced scale, CPU" with its training settings, and other models' entries stay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch

from services.tactile.hardness.checkpoint import save_checkpoint
from services.tactile.hardness.models import build_model
from services.tactile.hardness.runs import default_config
from services.tactile.hardness.suite import evaluate_model

pytestmark = pytest.mark.slow  # builds a ResNet34 and encodes two tiny datasets: ~3–7 s

OTHER = {"arch": "mobilenetv3s_lstm3", "scale": "CPU default",
         "stages": {"pretrain": {"rmse": 6.5, "r2": 0.9, "spearman": 0.94, "n": 256}},
         "fruit": {"kinds": {}, "dataset": {"name": "fruit-ripeness", "presses": 240}}}


def _pretrained_only(folder: Path, data: Path) -> Path:
    config = default_config("resnet34_lstm1", "pretrain", input_size=32, epochs=2, batch_size=4)
    torch.manual_seed(0)
    card = {"arch": config.arch, "stage": "pretrain", "config": config.to_dict(), "picks": [1, 7], "seed": 0,
            "data": {"name": "hardness-pretrain", "generator_version": "1.0.0", "presses": 8, "path": str(data),
                     "partial": False}, "train_presses": 5, "best_epoch": 2, "train_seconds": 90.0}
    return save_checkpoint(folder, build_model(config.arch), card)


def test_a_pretrained_only_checkpoint_gets_its_own_labelled_row(tiny_datasets: dict[str, Path], tmp_path: Path,
                                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # var/cache and docs/results land in tmp_path
    results = tmp_path / "docs" / "results" / "hardness.json"
    results.parent.mkdir(parents=True)
    results.write_text(json.dumps({"models": {"shipped": OTHER}}))
    pre = tiny_datasets["hardness-pretrain"]
    model = _pretrained_only(tmp_path / "resnet34_lstm1-32-f2", pre)

    entry = evaluate_model(model, model / "pretrained", {"pretrain": pre, "unseen": tiny_datasets[
        "hardness-unseen-shapes"], "fruit": pre, "loo_arm": pre}, plots=False, stage_roots=[pre])

    assert entry["scale"] == "reduced scale, CPU"
    assert set(entry["stages"]) == {"pretrain", "unseen_shapes"}  # no "unseen_shapes_finetuned"
    assert entry["stages"]["unseen_shapes"]["n"] == 3 and "rmse" in entry["stages"]["pretrain"]
    assert len(entry["skipped"]) == 2 and entry["skipped"][0].startswith("fruit: ")
    assert "pretrained-only" in entry["skipped"][0]
    assert entry["skipped"][1] == "loo_arm: a pretrained-only checkpoint has no arm-stage recipe (loo_arm takes a" \
                                  " fine-tuned model's)"
    assert list(entry["training_data"]) == ["pretrain"]
    run = entry["training_data"]["pretrain"]["run"]
    assert (run["train_presses"], run["epochs"], run["input_size"]) == (5, 2, 32)

    saved = json.loads(results.read_text())["models"]
    assert saved["shipped"] == OTHER and saved["resnet34_lstm1-32-f2"]["scale"] == "reduced scale, CPU"
    table = (results.parent / "hardness.md").read_text()
    assert "| resnet34_lstm1-32-f2 | reduced scale, CPU |" in table and "| shipped | CPU default | 6.50 |" in table
    note = "resnet34_lstm1-32-f2 pretrain data: hardness-pretrain 1.0.0, 8 presses; trained on 5 train-split presses,"
    assert note in table and "2 epochs (best 2), 32 px" in table
