"""Touching objects: a blob of two discs that touch is cut at the neck; one disc, or a long bar, stays whole."""

from __future__ import annotations

import cv2
import numpy as np

from services.segmentation.split import MIN_MINORITY_PX, split_minority, split_touching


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


def _orange_and_strawberry(strawberry_depth_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One blob: a big disc read as class 1 and, touching it, a small one read as classes 2 and 3 (the strawberry
    beside an orange in scenario Sc3, seed 15), the small one `strawberry_depth_m` from the camera (the big: 0.72)."""
    big, small = _discs((60, 60, 32)), _discs((105, 60, 14))
    classes = np.where(big, 1, 0)
    classes[small & ~big] = 2
    classes[small & ~big & (np.arange(200) % 2 == 0)] = 3  # two other classes, as the network read it
    depth = np.where(big, 0.72, np.where(small, strawberry_depth_m, 0.78))
    return big | small, classes, depth


def test_a_small_object_in_other_classes_is_cut_from_a_big_one_it_touches_where_depth_steps() -> None:
    mask, classes, depth = _orange_and_strawberry(0.78)
    rest, region = split_minority(mask, classes, majority=1, depth=depth)
    assert (region == (mask & (classes != 1))).all() and (rest == (classes == 1)).all()


def test_a_patch_of_other_classes_on_one_surface_or_a_small_one_stays_whole() -> None:
    mask, classes, depth = _orange_and_strawberry(0.725)  # the same depth as the big disc's rim: one object
    assert len(split_minority(mask, classes, majority=1, depth=depth)) == 1
    speck = _discs((60, 60, 32))
    classes = np.where(speck, 1, 0)
    classes[55:60, 55:60] = 2  # 25 px, under MIN_MINORITY_PX
    depth = np.where(speck, 0.72, 0.78)
    depth[55:60, 55:60] = 0.76
    assert MIN_MINORITY_PX > 25 and len(split_minority(speck, classes, majority=1, depth=depth)) == 1
