"""Action label ↔ delta mapping for both MULSA tasks."""

import math

import pytest

from services.mulsa import actions


def test_packing_round_trip_all_labels() -> None:
    seen = set()
    for label in range(actions.PACKING_CLASSES):
        ix, iy, iz = actions.packing_indices(label)
        assert actions.packing_label(ix, iy, iz) == label
        delta = actions.packing_delta(label)
        assert actions.packing_label_for_delta(*delta) == label
        seen.add(delta)
    assert len(seen) == 27


def test_pouring_round_trip_all_labels() -> None:
    seen = set()
    for label in range(actions.POURING_CLASSES):
        ix, iphi = actions.pouring_indices(label)
        assert actions.pouring_label(ix, iphi) == label
        delta = actions.pouring_delta(label)
        assert actions.pouring_label_for_delta(*delta) == label
        seen.add(delta)
    assert len(seen) == 9


def test_step_sizes_match_the_paper() -> None:
    # supplementary §4.1/§4.2: 0.3 mm in x/y, 1 mm in z, 0.07° for the cup
    assert actions.packing_delta(actions.packing_label(2, 0, 1)) == pytest.approx((0.3e-3, -0.3e-3, 0.0))
    assert actions.packing_delta(actions.packing_label(1, 1, 2)) == pytest.approx((0.0, 0.0, 1e-3))
    assert actions.packing_label(1, 1, 1) == 13
    dx, dphi = actions.pouring_delta(actions.pouring_label(0, 2))
    assert dx == pytest.approx(-0.3e-3)
    assert dphi == pytest.approx(math.radians(0.07))
    assert actions.pouring_label(1, 1) == 4


def test_small_moves_round_to_stay() -> None:
    assert actions.packing_label_for_delta(0.1e-3, -0.1e-3, 0.4e-3) == 13
    assert actions.pouring_label_for_delta(0.2e-3, 0.0) == actions.pouring_label(2, 1)


@pytest.mark.parametrize("bad", [-1, 27, 3.5])
def test_bad_packing_labels_are_refused(bad: float) -> None:
    with pytest.raises(ValueError):
        actions.packing_delta(bad)  # type: ignore[arg-type]


def test_bad_indices_and_tasks_are_refused() -> None:
    with pytest.raises(ValueError):
        actions.packing_label(3, 0, 0)
    with pytest.raises(ValueError):
        actions.pouring_indices(9)
    with pytest.raises(ValueError):
        actions.num_classes("stacking")
    assert actions.num_classes("pouring") == 9
    assert actions.delta("pouring", 4) == (0.0, 0.0) and actions.delta("packing", 26) == actions.packing_delta(26)
    with pytest.raises(ValueError):
        actions.delta("stacking", 0)
