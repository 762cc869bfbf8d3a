"""The fruit evaluation on a dataset folder in the fruit-ripeness format (kinds and stages relabelled
from tiny pretraining presses, so no arm presses are needed)."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import pytest

from services.tactile.hardness.evaluation import fruit

LABELS = [("mango", "unripe"), ("mango", "unripe"), ("mango", "ripe"), ("mango", "ripe"),
          ("banana", "unripe"), ("banana", "unripe"), ("banana", "ripe"), ("banana", "overripe")]


def _fruit_like(source: Path, out: Path) -> Path:
    shutil.copytree(source / "presses", out / "presses")
    card = json.loads((source / "card.json").read_text()) | {"name": "fruit-ripeness"}
    (out / "card.json").write_text(json.dumps(card))
    with open(source / "index.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for row, (kind, stage) in zip(rows, LABELS, strict=True):
        row.update(kind=kind, ripeness=stage, group=f"{kind}/{stage}", split="test")
    rows[7]["contact_fired"] = "False"
    with open(out / "index.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return out


def test_fruit_rank_tests_from_a_model_and_a_dataset(tiny_datasets: dict[str, Path], tiny_model: Path,
                                                     tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # the encoded-input cache (var/cache) lands in tmp_path
    root = _fruit_like(tiny_datasets["hardness-pretrain"], tmp_path / "fruit")
    result = fruit(tiny_model, root)
    kinds = result["kinds"]
    assert set(kinds) == {"mango", "banana"} and result["not_fired"] == 1
    assert [s["n"] for s in kinds["banana"]["stages"]] == [2, 1, 1]
    assert [(c["harder"], c["softer"]) for c in kinds["banana"]["comparisons"]] == [
        ("unripe", "ripe"), ("unripe", "overripe"), ("ripe", "overripe")]
    mango = kinds["mango"]["comparisons"][0]
    assert 0 <= mango["u"] <= 4 and 0 < mango["p"] <= 1 and mango["p"] == mango["p_raw"]
    fired = fruit(tiny_model, root, fired_only=True)["kinds"]["banana"]
    assert [s["stage"] for s in fired["stages"]] == ["unripe", "ripe"]  # the overripe press did not fire
