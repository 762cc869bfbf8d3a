"""Which detections a plan asks the arm to touch, and the "not found" facts for the rest."""

from __future__ import annotations

from dataclasses import dataclass

from schemas.analysis import AnalysisPlan, ObjectReport
from schemas.base import Vector3
from schemas.perception import Detection


@dataclass(frozen=True)
class Selection:
    targets: list[Detection]  # in the order they are pressed
    missing: list[ObjectReport]  # requested but not seen (fewer than asked for, or none at all)


def _reachable(detections: list[Detection]) -> list[Detection]:
    """Only detections with a base-frame centroid can be probed (no extrinsics: no target)."""
    return [d for d in detections if d.centroid_base is not None]


def select(plan: AnalysisPlan, detections: list[Detection]) -> Selection:
    """All detections for `all`; per named kind, the `count` most confident (every one when the count is
    open; one for a `single` request without a count). A kind seen fewer times than asked is reported."""
    found = sorted(_reachable(detections), key=lambda d: -d.score)
    if plan.intent == "all" or not plan.objects:
        return Selection(found, [])
    targets: list[Detection] = []
    missing: list[ObjectReport] = []
    for planned in plan.objects:
        # by identity: detections compare by value, masks included, and numpy masks have no truth value
        of_kind = [d for d in found if d.label == planned.kind and all(d is not t for t in targets)]
        wanted = planned.count or (1 if plan.intent == "single" else len(of_kind))
        targets += of_kind[:wanted]
        missing += [ObjectReport(kind=planned.kind) for _ in range(max(wanted - len(of_kind), 0 if of_kind else 1))]
    return Selection(targets, missing)


def press_order(targets: list[Detection]) -> list[Detection]:
    """A short arm path: nearest neighbour from the first target, in the base frame's x-y plane."""
    if not targets:
        return []
    left, path = list(targets[1:]), [targets[0]]
    while left:
        last = path[-1].centroid_base
        nearest = min(range(len(left)), key=lambda i: (left[i].centroid_base.x - last.x) ** 2
                      + (left[i].centroid_base.y - last.y) ** 2)
        path.append(left.pop(nearest))  # by index: `list.remove` compares detections, masks included
    return path


def where(detection: Detection) -> Vector3 | None:
    """Where the answer says the object is: the segmentation's `place_base` (its top, or a long object's
    middle; `services.segmentation.centroid.place`), else its centroid."""
    return detection.place_base or detection.centroid_base
