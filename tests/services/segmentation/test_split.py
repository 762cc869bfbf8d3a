"""Touching objects: a blob of two discs that touch is cut at the neck; one disc, or a long bar, stays whole."""

from __future__ import annotations

import cv2
import numpy as np

from services.segmentation.split import split_touching


def _discs(*circles: tuple[int, int, int]) -> np.ndarray:
    image = np.zeros((120, 200), np.uint8)
    for x, y, r in circles:
        cv2.circle(image, (x, y), r, 1, -1)
    return image.astype(bool)


def test_two_touching_discs_come_apart_at_the_neck() -> None:
    left, right = _discs((60, 60, 30)), _discs((115, 60, 26))  # overlap by 1 px: one connected blob
    pieces = split_touching(left | right)
    assert len(pieces) == 2
    big, small = sorted(pieces, key=lambda p: -p.sum())
    assert (big & left).sum() / big.sum() > 0.95 and (small & right).sum() / small.sum() > 0.95
    assert (big | small).sum() == (left | right).sum()  # every pixel goes to one piece


def test_one_disc_and_a_long_bar_stay_whole() -> None:
    disc = _discs((100, 60, 35))
    assert len(split_touching(disc)) == 1
    bar = np.zeros((120, 200), bool)
    bar[50:70, 10:190] = True
    assert len(split_touching(bar)) == 1
