"""Which detections a plan sends the arm to, in which order, and what is reported missing."""

from __future__ import annotations

import numpy as np

from schemas.analysis import AnalysisPlan, PlannedObject
from schemas.base import Vector3
from schemas.perception import Detection
from services.orchestrator.selection import press_order, select, where


def det(label: str, score: float, x: float, y: float, base: bool = True) -> Detection:
    return Detection(label=label, score=score, mask=np.zeros((4, 4), bool), box_xyxy=(0, 0, 1, 1),
                     centroid_px=(0.0, 0.0), centroid_base=Vector3(x=x, y=y, z=0.03) if base else None)


SCENE = [det("lime", 0.9, -0.1, -0.4), det("lime", 0.7, -0.2, -0.5), det("apple", 0.95, 0.0, -0.35),
         det("banana", 0.8, -0.25, -0.6, base=False)]


def plan(intent: str, *objects: tuple[str, int | None]) -> AnalysisPlan:
    return AnalysisPlan(property="hardness", intent=intent,
                        objects=[PlannedObject(kind=k, count=c) for k, c in objects])


def test_single_takes_the_most_confident_of_its_kind() -> None:
    chosen = select(plan("single", ("lime", 1)), SCENE)
    assert [(d.label, d.score) for d in chosen.targets] == [("lime", 0.9)] and chosen.missing == []


def test_superlative_takes_every_one_of_the_kind_and_all_takes_everything_reachable() -> None:
    assert [d.score for d in select(plan("superlative", ("lime", None)), SCENE).targets] == [0.9, 0.7]
    # the banana has no base-frame centroid (no extrinsics): it cannot be probed
    assert {d.label for d in select(plan("all"), SCENE).targets} == {"lime", "apple"}


def test_missing_and_short_kinds_are_reported() -> None:
    chosen = select(plan("multiple", ("apple", 2), ("kiwi", 1), ("banana", 1)), SCENE)
    assert [d.label for d in chosen.targets] == ["apple"]
    assert [r.kind for r in chosen.missing] == ["apple", "kiwi", "banana"]
    assert all(r.position_base is None for r in chosen.missing)


def test_press_order_is_a_nearest_neighbour_path() -> None:
    a, b, c = det("a", 1, 0.0, 0.0), det("b", 1, 0.3, 0.0), det("c", 1, 0.1, 0.0)
    assert [d.label for d in press_order([a, b, c])] == ["a", "c", "b"]
    assert press_order([]) == []


def test_detections_alike_but_for_their_masks_are_selected_and_ordered() -> None:
    """The oracle scores every detection 1.0: two limes then differ only in mask and place, and comparing
    them by value reaches the masks (numpy arrays have no truth value)."""
    first, second = det("lime", 1.0, 0.0, 0.0), det("lime", 1.0, 0.2, 0.0)
    first.mask[0, 0], second.mask[1, 1] = True, True
    far, near = det("apple", 1.0, 0.5, 0.0), det("lime", 1.0, 0.1, 0.0)
    near.mask[2, 2] = True
    chosen = select(plan("multiple", ("lime", 2), ("lime", 1)), [first, second, near])
    assert [d is x for d, x in zip(chosen.targets, (first, second, near), strict=True)] == [True] * 3
    assert [d.centroid_base.x for d in press_order([first, far, second, near])] == [0.0, 0.1, 0.2, 0.5]


def test_an_object_is_at_its_place_else_at_its_centroid() -> None:
    lime = det("lime", 0.9, -0.1, -0.4)
    assert where(lime) == lime.centroid_base  # no place (a backend's detection without one): the centroid
    place = Vector3(x=-0.11, y=-0.41, z=0.045)
    assert where(lime.model_copy(update={"place_base": place})) == place
    assert where(det("banana", 0.8, 0.0, 0.0, base=False)) is None
