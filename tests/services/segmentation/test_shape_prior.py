"""Shape prior: principal extents of a visible surface, the per-class fit, and relabelling by colour × size."""

from __future__ import annotations

import numpy as np
import pytest

from services.segmentation.centroid import Pinhole
from services.segmentation.instances import Instance
from services.segmentation.shape_prior import ShapePrior, extents_mm, fits_none, instance_extents, name_by_size, relabel

CAMERA = Pinhole(600.0, 600.0, 320.0, 240.0)


def _box_points(length_m: float, width_m: float, n: int = 4000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.stack([rng.uniform(0, length_m, n), rng.uniform(0, width_m, n), np.full(n, 0.6)], axis=1)


def test_extents_are_longest_first_and_do_not_turn_with_the_object() -> None:
    points = _box_points(0.08, 0.05)
    turn = np.radians(35)
    rotation = np.array([[np.cos(turn), -np.sin(turn), 0], [np.sin(turn), np.cos(turn), 0], [0, 0, 1]])
    for cloud in (points, points @ rotation.T):
        extents = extents_mm(cloud)
        assert extents[0] == pytest.approx(80 * 0.96, rel=0.02)  # the 2nd–98th percentile span
        assert extents[1] == pytest.approx(50 * 0.96, rel=0.02)
        assert extents[2] == 1.0  # a flat patch: floored, so its log is finite
    assert extents_mm(points[:10]) is None


def test_instance_extents_back_project_the_mask_at_its_depth() -> None:
    mask = np.zeros((480, 640), bool)
    mask[200:260, 300:400] = True  # 100 × 60 px at 0.6 m, 1 mm a pixel
    depth = np.full(mask.shape, 0.6, np.float32)
    extents = instance_extents(mask, depth, CAMERA, band_px=5)
    # the edge band leaves ~96 × 56 px, of which the 2nd–98th percentiles span 96 %
    assert extents[0] == pytest.approx(92, abs=2) and extents[1] == pytest.approx(52, abs=2)


_SIZES = np.linspace(0.85, 1.15, 12)  # each kind's extents grow together with its size
PRIOR = ShapePrior.fit({"lemon": [np.array([58.0, 43.0, 15.0]) * s for s in _SIZES],
                        "tomato": [np.array([53.0, 51.0, 18.0]) * s for s in _SIZES],
                        "kiwi": [np.array([52.0, 41.0, 14.0])] * 5})  # too few: no opinion


def test_fit_keeps_classes_with_enough_samples_and_floors_the_spread() -> None:
    assert set(PRIOR.mean) == {"lemon", "tomato"}
    assert np.exp(PRIOR.mean["lemon"][0]) == pytest.approx(58.0, rel=0.01)
    assert min(np.linalg.eigvalsh(np.array(PRIOR.cov["tomato"]))) >= 0.03**2 - 1e-12


def test_save_and_load_round_trip(tmp_path) -> None:
    PRIOR.save(tmp_path)
    assert ShapePrior.load(tmp_path) == PRIOR
    assert ShapePrior.load(tmp_path / "missing") is None


def _instance(label: str, scores: dict[str, float] | None) -> Instance:
    return Instance(label, (scores or {}).get(label, 1.0), np.ones((2, 2), bool), scores)


def test_a_round_blob_the_colour_calls_lemon_becomes_a_tomato() -> None:
    found = relabel(_instance("lemon", {"lemon": 0.7, "tomato": 0.25, "lime": 0.01}), np.array([55.0, 53, 18]), PRIOR)
    assert found.label == "tomato" and 0.5 < found.score <= 1.0


def test_roundness_not_size_tells_a_small_tomato_from_a_lemon() -> None:
    small_round = np.array([47.0, 46.0, 16.0])  # smaller than most tomatoes, as small as a short lemon
    found = relabel(_instance("lemon", {"lemon": 0.75, "tomato": 0.24}), small_round, PRIOR)
    assert found.label == "tomato"


def test_a_long_blob_stays_a_lemon_and_scores_its_posterior() -> None:
    found = relabel(_instance("lemon", {"lemon": 0.7, "tomato": 0.25}), np.array([58.0, 43, 15]), PRIOR)
    assert found.label == "lemon" and found.score > 0.7


def test_shape_cannot_pick_a_class_the_colour_does_not_see_or_the_prior_does_not_know() -> None:
    round_blob = np.array([55.0, 53, 18])
    assert relabel(_instance("lemon", {"lemon": 0.97, "tomato": 0.01}), round_blob, PRIOR).label == "lemon"
    assert relabel(_instance("kiwi", {"kiwi": 0.6, "tomato": 0.3}), round_blob, PRIOR).label == "kiwi"
    merged = _instance("lemon", {"lemon": 0.45, "tomato": 0.4})  # two touching fruit: no kind is this size
    assert relabel(merged, np.array([110.0, 52, 18]), PRIOR) is merged
    unchanged = _instance("lemon", None)
    assert relabel(unchanged, round_blob, PRIOR) is unchanged
    assert relabel(_instance("lemon", {"lemon": 0.7, "tomato": 0.25}), None, PRIOR).label == "lemon"


def test_fits_none_only_when_no_known_candidate_is_the_blobs_size() -> None:
    assert fits_none(_instance("lemon", {"lemon": 0.5, "tomato": 0.4}), np.array([110.0, 52, 18]), PRIOR)
    assert not fits_none(_instance("lemon", {"lemon": 0.5, "tomato": 0.4}), np.array([58.0, 43, 15]), PRIOR)
    assert not fits_none(_instance("kiwi", {"kiwi": 0.9}), np.array([110.0, 52, 18]), PRIOR)  # no size on record
    assert not fits_none(_instance("lemon", {"lemon": 0.5}), None, PRIOR)


def test_a_region_cut_along_the_classes_is_named_by_size_among_faint_colour_candidates() -> None:
    round_blob = np.array([55.0, 53, 18])
    found = name_by_size(_instance("lemon", {"lemon": 0.98, "tomato": 0.01}), round_blob, PRIOR)
    assert found is not None and found.label == "tomato"  # relabel keeps it a lemon (tomato under min_colour)
    faint = _instance("lemon", {"lemon": 0.996, "tomato": 0.004})  # tomato under the floor, and no lemon is round
    assert name_by_size(faint, round_blob, PRIOR) is None
    assert name_by_size(_instance("lemon", {"lemon": 0.6, "tomato": 0.4}), np.array([110.0, 52, 18]), PRIOR) is None
    assert name_by_size(_instance("lemon", {"lemon": 0.6}), None, PRIOR) is None
