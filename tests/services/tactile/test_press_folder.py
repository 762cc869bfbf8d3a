"""Press sequences read from image folders: TactEx's names and the one-sequence layout."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from services.tactile.press_folder import PressFolderError, find_presses
from tests.services.tactile.test_metrics import DATA, needs_data


@needs_data
def test_the_real_tactex_samples_are_four_complete_sequences() -> None:
    presses = find_presses(DATA)
    assert [p.name for p in presses] == ["banana_0_0", "banana_1_0", "lime_0_0", "lime_1_0"]
    assert [p.name for p in presses[0].frames] == [f"banana_0_Contact{i}_0.png" for i in range(1, 9)]
    reference, frames = presses[0].load()
    assert reference.shape == (512, 512, 3) and frames.shape == (8, 512, 512, 3) and frames.dtype == np.uint8


def _write(folder: Path, names: list[str]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for i, name in enumerate(names):
        cv2.imwrite(str(folder / name), np.full((32, 32, 3), i * 10, np.uint8))


def test_a_folder_with_one_reference_and_eight_frames_is_one_sequence(tmp_path: Path) -> None:
    _write(tmp_path / "lemon", ["reference.png", *(f"c{i}.png" for i in range(1, 9))])
    (press,) = find_presses(tmp_path / "lemon")
    assert press.name == "lemon" and press.reference.name == "reference.png"
    assert [p.name for p in press.frames] == [f"c{i}.png" for i in range(1, 9)]


def test_incomplete_folders_are_refused_clearly(tmp_path: Path) -> None:
    _write(tmp_path / "short", ["ref.png", *(f"c{i}.png" for i in range(1, 8))])
    with pytest.raises(PressFolderError, match="1 reference and 7 other"):
        find_presses(tmp_path / "short")
    _write(tmp_path / "tactex", ["kiwi_0_Ref_0.png", *(f"kiwi_0_Contact{i}_0.png" for i in range(1, 8))])
    with pytest.raises(PressFolderError, match="no press sequence"):  # Contact8 missing
        find_presses(tmp_path / "tactex")
    with pytest.raises(PressFolderError, match="not a folder"):
        find_presses(tmp_path / "missing")
