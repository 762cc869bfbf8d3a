"""The pipeline's scenarios Sc1–Sc4 (TactEx paper, Table 1) and their grading against rig truth.

Sc1: the property of one named object (a scene of 3). Sc2: the most-X of two objects of one kind, at
different ripeness stages (a scene of 3). Sc3: three named kinds (a scene of 4). Sc4: all fruits, none
named (a scene of 5 with 3–5 kinds). Object-level success (OL-SR, paper §2.5): the object was found
where it is, measured, and communicated — its value stated with its right region. Scenario-level
success (SL-SR): every object of the scenario succeeded and, for Sc2, the answer names the right one.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field, replace

import numpy as np

from schemas.analysis import AnalysisAnswer, ObjectReport
from services.llm import degrees
from services.llm.facts import facts_of
from services.llm.judge import names_extreme
from services.llm.reading import placed
from sim_rig.objects.catalogue import kind as catalogue_kind
from sim_rig.scene import Scene, SceneObject, generate

SCENARIOS = ("Sc1", "Sc2", "Sc3", "Sc4")
ADJECTIVE = {"hardness": "hard", "softness": "soft", "ripeness": "ripe"}
MOST = {"hardness": "hardest", "softness": "softest", "ripeness": "ripest"}
POSITION_TOLERANCE_M = 0.02  # a centroid this close lands the probe on the object ...


def position_tolerance_m(obj: SceneObject) -> float:
    """... or within half its footprint: a curved banana's visible centroid is ~40 mm from its origin."""
    return max(POSITION_TOLERANCE_M, 0.5 * obj.footprint_radius_m())
HARDNESS_TOLERANCE = 15.0  # Shore 00: "measured" means a sane value, not a model benchmark (paper §2.5)
SHORE_BANDS = ((0.0, 40.0), (40.0, 60.0), (60.0, 75.0), (75.0, 85.0), (85.0, 100.0))  # true Shore 00, for the errors


@dataclass(frozen=True)
class ScenarioCase:
    scenario: str
    seed: int
    scene: Scene
    question: str
    targets: tuple[str, ...]  # names of the scene objects the question is about
    extreme: str | None = None  # Sc2: the property the answer must single out ("ripeness" …)


@dataclass
class Grade:
    scenario: str
    seed: int
    objects: int
    succeeded: int
    extreme_right: bool | None
    failures: list[str] = field(default_factory=list)
    readings: list[tuple[float, float]] = field(default_factory=list)  # (true, measured) Shore 00, targets found

    @property
    def ol_sr(self) -> float:
        return self.succeeded / self.objects if self.objects else 0.0

    @property
    def success(self) -> bool:
        return self.succeeded == self.objects and self.extreme_right is not False


def _restaged(scene: Scene, stages: dict[int, str]) -> Scene:
    """The same placement with some objects at other ripeness stages (Shore 00 drawn anew)."""
    objects = [SceneObject(kind=o.kind, ripeness=stages.get(i, o.ripeness), x=o.x, y=o.y, yaw_deg=o.yaw_deg)
               for i, o in enumerate(scene.objects)]
    return Scene(name=scene.name, seed=scene.seed, workspace=scene.workspace, objects=objects).resolve()


def _generated(seed: int, n: int, accept, kinds: list[str] | None = None) -> Scene:  # noqa: ANN001
    for attempt in range(200):
        try:
            scene = generate(seed * 1009 + attempt, n, kinds=kinds)
        except ValueError:
            continue
        if accept(scene):
            return scene
    raise RuntimeError(f"no scene for seed {seed}")


def build(scenario: str, seed: int) -> ScenarioCase:
    """Scenario `scenario`'s case `seed`, on TactEx's rig: camera, arm and GelSight, no microphone."""
    case = _case(scenario, seed)
    return replace(case, scene=case.scene.model_copy(update={"contact_mic": False}))


def _case(scenario: str, seed: int) -> ScenarioCase:
    rng = np.random.default_rng([seed, SCENARIOS.index(scenario)])
    prop = str(rng.choice(list(ADJECTIVE)))
    if scenario == "Sc1":
        scene = _generated(seed, 3, lambda s: len({o.kind for o in s.objects}) == 3)
        target = scene.objects[int(rng.integers(3))]
        return ScenarioCase(scenario, seed, scene, f"How {ADJECTIVE[prop]} is the {target.kind}?", (target.name,))
    if scenario == "Sc2":
        pair = [str(k) for k in rng.choice(sorted(_two_stage_kinds()), size=2, replace=False)]
        scene = _generated(seed, 3, lambda s: Counter(o.kind for o in s.objects)[pair[0]] == 2, kinds=pair)
        twins = [i for i, o in enumerate(scene.objects) if o.kind == pair[0]]
        stages = [s.name for s in catalogue_kind(pair[0]).stages]
        chosen = rng.choice(len(stages), size=2, replace=False)
        scene = _restaged(scene, {twins[0]: stages[chosen[0]], twins[1]: stages[chosen[1]]})
        names = tuple(scene.objects[i].name for i in twins)
        return ScenarioCase(scenario, seed, scene, f"Which {pair[0]} is the {MOST[prop]}?", names, extreme=prop)
    if scenario == "Sc3":
        scene = _generated(seed, 4, lambda s: len({o.kind for o in s.objects}) == 4)
        picked = sorted(int(i) for i in rng.choice(4, size=3, replace=False))
        kinds = [scene.objects[i].kind for i in picked]
        question = f"Summarize the {prop} of the {kinds[0]}, the {kinds[1]} and the {kinds[2]}."
        return ScenarioCase(scenario, seed, scene, question, tuple(scene.objects[i].name for i in picked))
    if scenario == "Sc4":
        scene = _generated(seed, 5, lambda s: 3 <= len({o.kind for o in s.objects}) <= 5)
        return ScenarioCase(scenario, seed, scene, f"Summarize the {prop} of all fruits in the scene.",
                            tuple(o.name for o in scene.objects))
    raise ValueError(f"unknown scenario {scenario!r}; known: {', '.join(SCENARIOS)}")


def _two_stage_kinds() -> list[str]:
    from sim_rig.objects.catalogue import PRODUCE

    return [k for k in PRODUCE if len(catalogue_kind(k).stages) >= 2]


def _distance(report: ObjectReport, obj: SceneObject) -> float:
    p = report.position_base
    return math.inf if p is None else math.hypot(p.x - obj.x, p.y - obj.y)


def grade(case: ScenarioCase, answer: AnalysisAnswer | None, error: str | None = None,
          hardness_tolerance: float = HARDNESS_TOLERANCE) -> Grade:
    """Grade one finished job (None: the job failed) against the scene it ran on."""
    truth = {o.name: o for o in case.scene.objects}
    targets = [truth[n] for n in case.targets]
    result = Grade(case.scenario, case.seed, len(targets), 0, None)
    if answer is None:
        result.failures.append(f"job failed: {error}")
        result.extreme_right = False if case.extreme else None
        return result
    facts = facts_of(answer.objects)
    stated = placed(answer.text, facts)
    used: set[int] = set()
    matched: dict[str, int] = {}
    for obj in targets:
        candidates = [i for i, r in enumerate(answer.objects) if r.kind == obj.kind and i not in used]
        best = min(candidates, key=lambda i: _distance(answer.objects[i], obj), default=None)
        report = answer.objects[best] if best is not None else None
        if report is None or _distance(report, obj) > position_tolerance_m(obj):
            where = "not reported" if report is None else f"{_distance(report, obj) * 1000:.0f} mm off"
            result.failures.append(f"{obj.name}: not found where it is ({where})")
            continue
        used.add(best)
        matched[obj.name] = best
        if report.shore00 is not None:
            result.readings.append((obj.shore00, report.shore00))
        if report.shore00 is None or abs(report.shore00 - obj.shore00) > hardness_tolerance:
            result.failures.append(f"{obj.name}: measured {report.shore00} vs true {obj.shore00:.1f} Shore 00"
                                   + (f" ({report.error})" if report.error else ""))
            continue
        if best not in stated:  # its value with the region of where it was found (near a border: either)
            result.failures.append(f"{obj.name}: not communicated with its value and region")
            continue
        result.succeeded += 1
    if case.extreme:
        result.extreme_right = _extreme_named(case, answer, targets, matched, facts)
        if not result.extreme_right:
            result.failures.append("the answer does not single out the right one")
    return result


def reading_errors(grades: list[Grade], bands: tuple[tuple[float, float], ...] = SHORE_BANDS) -> list[dict]:
    """Measured minus true Shore 00 of every target found where it is, per band of true Shore 00 (the last band
    holds its top): readings, mean error (a model that reads towards the middle shows here) and RMSE."""
    out = []
    for i, (lo, hi) in enumerate(bands):
        top = i == len(bands) - 1
        errors = [m - t for g in grades for t, m in g.readings if lo <= t < hi or (top and t == hi)]
        if errors:
            out.append({"band": f"{lo:g}-{hi:g}", "n": len(errors), "mean_error": round(float(np.mean(errors)), 2),
                        "rmse": round(float(np.sqrt(np.mean(np.square(errors)))), 2)})
    return out


def _extreme_named(case: ScenarioCase, answer: AnalysisAnswer, targets: list[SceneObject],
                   matched: dict[str, int], facts) -> bool:  # noqa: ANN001
    """True extreme(s) by the scene's Shore 00 (ties within the writer's closeness count as either)."""
    assert case.extreme is not None
    scores = {o.name: degrees.score(case.extreme, "most", o.shore00) for o in targets}  # type: ignore[arg-type]
    best = max(scores.values())
    winners = [n for n, s in scores.items() if best - s < degrees.CLOSE_SHORE00 and n in matched]
    candidates = [facts[matched[n]] for n in winners if facts[matched[n]].found]
    return bool(candidates) and names_extreme(answer.text, candidates)
