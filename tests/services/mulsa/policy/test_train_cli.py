"""`tactex train mulsa` end to end on a tiny dataset written in the demonstration-dataset format."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from services.cli.main import app
from services.mulsa.datasets import read_episodes, read_table
from services.mulsa.datasets.episodes import plan
from services.mulsa.datasets.index import write_index
from services.mulsa.datasets.layout import STREAMS
from services.mulsa.datasets.record import EpisodeRecord
from services.mulsa.datasets.storage import write_episode
from services.mulsa.policy.checkpoints import load_checkpoint
from services.mulsa.policy.prior import class_counts


def _tiny_dataset(root, steps=(6, 5)) -> None:
    rng = np.random.default_rng(0)
    for index, n in enumerate(steps):
        episode = plan("pouring", ("start_60g", "start_100g"), len(steps), seed=1)[index]
        table = {"action": rng.integers(0, 9, n).astype(np.int16),
                 "pose": rng.normal(size=(n, 6)).astype(np.float32),
                 "torques": rng.normal(size=(n, 7)).astype(np.float32),
                 "scale_g": rng.normal(size=n).astype(np.float32),
                 "shear_mm": rng.normal(size=(n, 2)).astype(np.float32),
                 "time_s": (np.arange(n) / 10).astype(np.float32), "success": np.arange(n) == n - 1}
        frames = {s: rng.integers(0, 256, (n, 24, 32, 3), dtype=np.uint8) for s in STREAMS}
        audio = (0.1 * rng.normal(size=(2, n * 4410))).astype(np.float32)
        meta = {**episode.as_dict(), "length": n, "success": True}
        write_episode(root, EpisodeRecord(episode, frames, table, audio, meta))
    write_index(root, list(range(len(steps))))


@pytest.mark.slow
def test_train_mulsa_writes_a_loadable_checkpoint(tmp_path) -> None:
    _tiny_dataset(tmp_path / "data")
    result = CliRunner().invoke(app, ["train", "mulsa", "--task", "pouring", "--model", "concat", "--data",
                                      str(tmp_path / "data"), "--epochs", "1", "--batch-size", "4", "--max-steps",
                                      "1", "--out", str(tmp_path / "model"), "--threads", "1"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["train_samples"] + summary["val_samples"] == 11
    model, card = load_checkpoint(tmp_path / "model")
    assert (card["model"], card["task"], card["profile"]) == ("concat", "pouring", "cpu")
    assert card["command"].startswith("tactex train mulsa")
    assert model.config.num_actions == 9
    train_labels = [a for e in read_episodes(tmp_path / "data") if e["split"] == "train"
                    for a in read_table(tmp_path / "data", e["index"])["action"]]
    assert card["class_counts"] == np.bincount(train_labels, minlength=9).tolist()
    # cards from before the counts were recorded: counted from the training split of the card's dataset
    older = {k: v for k, v in card.items() if k != "class_counts"}
    assert class_counts(older).tolist() == card["class_counts"]


def test_missing_data_and_unknown_models_are_refused(tmp_path) -> None:
    runner = CliRunner()
    result = runner.invoke(app, ["train", "mulsa", "--task", "pouring", "--data", str(tmp_path / "none")])
    assert result.exit_code == 1 and "no MULSA dataset" in result.output
    result = runner.invoke(app, ["train", "mulsa", "--task", "pouring", "--model", "gpt"])
    assert result.exit_code == 2 and "unknown model" in result.output
    result = runner.invoke(app, ["train", "mulsa", "--task", "stacking"])
    assert result.exit_code == 2
