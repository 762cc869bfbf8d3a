"""Rehearsal draws from the data the init checkpoint was trained on, one folder or several."""

from __future__ import annotations

from pathlib import Path

import pytest

from services.tactile.datasets import DatasetIndex
from services.tactile.hardness.checkpoint import CheckpointError
from services.tactile.hardness.runs import default_config, rehearsal_set


def _card(*roots: Path) -> dict:
    return {"data": {"path": ",".join(str(r) for r in roots)}}


def test_a_checkpoint_fine_tuned_on_several_sets_rehearses_all_of_them(tiny_datasets: dict[str, Path],
                                                                       tmp_path: Path,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # the encoding cache lands in tmp_path
    pre, fine = tiny_datasets["hardness-pretrain"], tiny_datasets["hardness-finetune"]
    config = default_config("mobilenetv3s_lstm3", "finetune", input_size=32, rehearsal=100.0)  # asks for all
    replay, record = rehearsal_set(config, _card(pre, fine), n_finetune=1)
    train = [r for root in (pre, fine) for r in DatasetIndex(root).split("train")]
    assert replay is not None and len(replay) == len(train) == record["presses"]
    assert {r.group for r in replay.rows} >= {r.group for r in DatasetIndex(fine).split("train")}
    assert record["path"] == f"{pre},{fine}" and record["name"] == "hardness-pretrain + hardness-finetune"


def test_rehearsal_refuses_when_a_folder_is_missing(tiny_datasets: dict[str, Path], tmp_path: Path) -> None:
    config = default_config("mobilenetv3s_lstm3", "finetune", input_size=32, rehearsal=1.0)
    with pytest.raises(CheckpointError, match="not a dataset folder"):
        rehearsal_set(config, _card(tiny_datasets["hardness-pretrain"], tmp_path / "gone"), n_finetune=4)
    assert rehearsal_set(default_config("mobilenetv3s_lstm3", "finetune", rehearsal=0.0), None, 4) == (None, None)
