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
        of_kind = [d for d in found if d.label == planned.kind and d not in targets]
        wanted = planned.count or (1 if plan.intent == "single" else len(of_kind))
        targets += of_kind[:wanted]
        missing += [ObjectReport(kind=planned.kind) for _ in range(max(wanted - len(of_kind), 0 if of_kind else 1))]
    return Selection(targets, missing)


def press_order(targets: list[Detection]) -> list[Detection]:
    """A short arm path: nearest neighbour from the first target, in the base frame's x-y plane."""
    if not targets:
        return []
    todo, path = list(targets[1:]), [targets[0]]
    while todo:
        last = path[-1].centroid_base
        nearest = min(todo, key=lambda d: (d.centroid_base.x - last.x) ** 2 + (d.centroid_base.y - last.y) ** 2)
        todo.remove(nearest)
        path.append(nearest)
    return path


def where(detection: Detection) -> Vector3 | None:
    """Where the object is and is pressed: its top. On round fruit the top lies 1-3 mm from the point above
    the centre of mass; the TactEx centroid lies 10-20 mm towards the oblique camera, down the side."""
    return detection.top_base or detection.centroid_base
