"""Press sequences stored as image files: a reference and 8 contact frames per sequence.

Two layouts are read:
- TactEx's naming, several sequences per folder: `<object>_<pose>_Ref_<k>.png` and
  `<object>_<pose>_Contact<i>_<k>.png` (i = 1…8), as in `shared/data/tactex_gelsight_samples/`;
- one sequence per folder: an image whose name contains "ref" and the contact frames, in name order.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")
_TACTEX_NAME = re.compile(r"^(?P<object>.+?)_(?P<pose>\d+)_(?:Ref|Contact(?P<contact>\d+))_(?P<take>\d+)$")


class PressFolderError(ValueError):
    """The folder holds no complete press sequence, or an image cannot be read."""


@dataclass(frozen=True)
class PressFiles:
    name: str
    reference: Path
    frames: tuple[Path, ...]

    def load(self) -> tuple[np.ndarray, np.ndarray]:
        """(reference H×W×3, frames N×H×W×3) as RGB uint8."""
        return read_rgb(self.reference), np.stack([read_rgb(p) for p in self.frames])


def read_rgb(path: Path) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise PressFolderError(f"cannot read an image from {path}")
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def _tactex_sequences(images: list[Path], frames: int) -> list[PressFiles]:
    groups: dict[str, dict[int, Path]] = {}
    for path in images:
        match = _TACTEX_NAME.match(path.stem)
        if match:
            name = f"{match['object']}_{match['pose']}_{match['take']}"
            groups.setdefault(name, {})[int(match["contact"] or 0)] = path
    return [PressFiles(name, found[0], tuple(found[i] for i in range(1, frames + 1)))
            for name, found in sorted(groups.items()) if all(i in found for i in range(frames + 1))]


def find_presses(folder: Path, frames: int = 8) -> list[PressFiles]:
    """Every complete sequence (reference + `frames` contact frames) in `folder`."""
    if not folder.is_dir():
        raise PressFolderError(f"{folder} is not a folder")
    images = sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    found = _tactex_sequences(images, frames)
    if found:
        return found
    references = [p for p in images if "ref" in p.stem.lower()]
    contacts = [p for p in images if p not in references]
    if len(references) == 1 and len(contacts) == frames:
        return [PressFiles(folder.name, references[0], tuple(contacts))]
    raise PressFolderError(f"{folder}: no press sequence found (want one image named *ref* and {frames} contact "
                           f"frames, or TactEx's <object>_<pose>_Ref_<k>/_Contact<i>_<k> names); "
                           f"found {len(references)} reference and {len(contacts)} other images")
