"""Per-pixel classes → instances: connected components, majority label, specks dropped; the class map."""

from __future__ import annotations

import numpy as np
import pytest

from services.segmentation.inference import argmax_planes
from services.segmentation.instances import box_xyxy, instances

NAMES = ["background", "apple", "lime"]


def test_two_blobs_of_one_class_are_two_instances_and_specks_are_dropped() -> None:
    classes = np.zeros((60, 80), np.uint8)
    classes[5:20, 5:20] = 1
    classes[30:50, 40:70] = 1
    classes[55:57, 2:4] = 2  # a 4-pixel speck
    found = instances(classes, None, NAMES, min_area_px=10)
    assert sorted(i.label for i in found) == ["apple", "apple"]
    assert sorted(int(i.mask.sum()) for i in found) == [225, 600]
    big = max(found, key=lambda i: i.mask.sum())
    assert box_xyxy(big.mask) == (40.0, 30.0, 70.0, 50.0)


def test_a_blob_with_some_wrong_pixels_is_one_instance_with_the_majority_label_and_its_score() -> None:
    classes = np.zeros((40, 40), np.uint8)
    classes[10:30, 10:30] = 2
    classes[10:14, 10:30] = 1  # 20 % of the lime's pixels say apple
    logits = np.zeros((3, 40, 40), np.float32)
    logits[2][classes == 2], logits[1][classes == 1] = np.log(18.0), np.log(6.0)  # lime p = 0.9 where it wins
    found = instances(classes, logits, NAMES, min_area_px=10)
    assert len(found) == 1 and found[0].label == "lime"
    lime_where_apple_wins = 1 / (1 + 6 + 1)
    assert found[0].score == pytest.approx(0.9 * 0.8 + lime_where_apple_wins * 0.2)
    assert found[0].mask.sum() == 400
    scores = found[0].class_scores
    assert set(scores) == {"apple", "lime"} and scores["lime"] == pytest.approx(found[0].score, rel=1e-5)
    assert sum(scores.values()) < 1.0  # the background's share is left out


def test_argmax_planes_is_numpy_argmax_ties_included() -> None:
    rng = np.random.default_rng(0)
    scores = rng.integers(0, 4, (19, 30, 40)).astype(np.float32)  # many ties: the first plane wins, as argmax
    assert np.array_equal(argmax_planes(scores), scores.argmax(axis=0))
