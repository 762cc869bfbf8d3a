"""Encoded-dataset cache: built once, reused, and readable from a folder still being generated."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from services.tactile.datasets import DatasetIndex
from services.tactile.hardness.cache import PressList, encode_dataset
from services.tactile.hardness.sequences import encode_sequence


def test_cache_is_built_once_and_matches_direct_encoding(tiny_datasets: dict[str, Path], tmp_path: Path) -> None:
    root = tiny_datasets["hardness-finetune"]
    first = encode_dataset(root, (1, 7), 32, tmp_path)
    files = list(tmp_path.glob("hardness-finetune-*.npy"))
    assert len(files) == 1 and first.x.shape == (7, 2, 32, 32, 3)
    again = encode_dataset(root, (1, 7), 32, tmp_path)
    assert isinstance(again.x, np.memmap) and np.array_equal(again.x, first.x)
    index = DatasetIndex(root)
    reference, frames, _ = index.load(3)
    assert np.array_equal(first.x[3], encode_sequence(reference, frames, (1, 7), 32))
    assert first.shore00.tolist() == index.shore00().tolist() and not first.dataset["partial"]
    encode_dataset(root, (1, 3, 5, 7), 32, tmp_path)  # another input config: another cache file
    assert len(list(tmp_path.glob("hardness-finetune-*.npy"))) == 2


def test_a_folder_still_being_generated_is_read_from_press_metadata(tiny_datasets: dict[str, Path],
                                                                    tmp_path: Path) -> None:
    done = tiny_datasets["hardness-pretrain"]
    partial = tmp_path / "partial"
    shutil.copytree(done / "presses", partial / "presses")
    (partial / "presses" / "000007.npz").unlink()  # not written yet
    presses = PressList.read(partial)
    assert presses.ref["partial"] and presses.ref["name"] == "hardness-pretrain"
    assert presses.rows == DatasetIndex(done).rows[:7]
