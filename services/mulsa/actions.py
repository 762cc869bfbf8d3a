"""Discrete MULSA action labels and their end-effector deltas (the one place the mapping lives).

Each controlled axis takes one of three moves, index 0: −δ, 1: 0, 2: +δ (MULSA supplementary §4).
Packing moves x, y, z (27 classes, label = 9·ix + 3·iy + iz); pouring moves x and the cup angle φ
(9 classes, label = 3·ix + iφ). The dataset helper labels demonstrations with these functions and the
closed loop turns predicted labels back into deltas with them, so both sides agree by construction.
"""

from __future__ import annotations

import math

PACKING_DX_M = 0.3e-3
PACKING_DY_M = 0.3e-3
PACKING_DZ_M = 1.0e-3
POURING_DX_M = 0.3e-3
POURING_DPHI_RAD = math.radians(0.07)

PACKING_CLASSES = 27
POURING_CLASSES = 9
NUM_CLASSES: dict[str, int] = {"packing": PACKING_CLASSES, "pouring": POURING_CLASSES}

# index → signed unit step: 0 is "minus δ", 1 is "stay", 2 is "plus δ"
_STEP_SIGN = (-1.0, 0.0, 1.0)


def _check_index(name: str, index: int) -> int:
    if index not in (0, 1, 2):
        raise ValueError(f"{name} must be 0 (-δ), 1 (0) or 2 (+δ), got {index!r}")
    return int(index)


def _check_label(label: int, classes: int, task: str) -> int:
    if not 0 <= int(label) < classes or int(label) != label:
        raise ValueError(f"{task} label must be an integer in [0, {classes}), got {label!r}")
    return int(label)


def packing_label(ix: int, iy: int, iz: int) -> int:
    """Class label for one packing move; each index is 0 (−δ), 1 (0) or 2 (+δ)."""
    return 9 * _check_index("ix", ix) + 3 * _check_index("iy", iy) + _check_index("iz", iz)


def packing_indices(label: int) -> tuple[int, int, int]:
    """Inverse of `packing_label`: (ix, iy, iz)."""
    label = _check_label(label, PACKING_CLASSES, "packing")
    return label // 9, (label // 3) % 3, label % 3


def packing_delta(label: int) -> tuple[float, float, float]:
    """End-effector translation (dx, dy, dz) in metres for a packing label."""
    ix, iy, iz = packing_indices(label)
    return (_STEP_SIGN[ix] * PACKING_DX_M, _STEP_SIGN[iy] * PACKING_DY_M, _STEP_SIGN[iz] * PACKING_DZ_M)


def pouring_label(ix: int, iphi: int) -> int:
    """Class label for one pouring move; each index is 0 (−δ), 1 (0) or 2 (+δ)."""
    return 3 * _check_index("ix", ix) + _check_index("iphi", iphi)


def pouring_indices(label: int) -> tuple[int, int]:
    """Inverse of `pouring_label`: (ix, iphi)."""
    label = _check_label(label, POURING_CLASSES, "pouring")
    return label // 3, label % 3


def pouring_delta(label: int) -> tuple[float, float]:
    """(dx metres, dphi radians) for a pouring label."""
    ix, iphi = pouring_indices(label)
    return (_STEP_SIGN[ix] * POURING_DX_M, _STEP_SIGN[iphi] * POURING_DPHI_RAD)


def num_classes(task: str) -> int:
    """Number of action classes of a task ("packing" or "pouring")."""
    try:
        return NUM_CLASSES[task]
    except KeyError:
        raise ValueError(f"unknown MULSA task {task!r}; expected one of {sorted(NUM_CLASSES)}") from None


def _index_for(delta: float, step: float) -> int:
    # nearest of {−δ, 0, +δ}: moves under half a step count as "stay"
    if delta <= -step / 2:
        return 0
    if delta >= step / 2:
        return 2
    return 1


def packing_label_for_delta(dx: float, dy: float, dz: float) -> int:
    """Nearest packing label for a translation in metres (inverse of `packing_delta`)."""
    return packing_label(
        _index_for(dx, PACKING_DX_M), _index_for(dy, PACKING_DY_M), _index_for(dz, PACKING_DZ_M)
    )


def pouring_label_for_delta(dx: float, dphi: float) -> int:
    """Nearest pouring label for (dx metres, dphi radians) (inverse of `pouring_delta`)."""
    return pouring_label(_index_for(dx, POURING_DX_M), _index_for(dphi, POURING_DPHI_RAD))


_DELTAS = {"packing": packing_delta, "pouring": pouring_delta}


def delta(task: str, label: int) -> tuple[float, ...]:
    """The delta of LABEL for TASK: packing (dx, dy, dz) m, pouring (dx m, dphi rad)."""
    num_classes(task)  # refuses unknown tasks with the same message
    return _DELTAS[task](label)
