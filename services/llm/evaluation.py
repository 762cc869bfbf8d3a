"""The language benchmark's cases: generated scenes, Sc1–Sc4 questions with their expected plans, facts.

A case is a seeded scene of 1–6 objects from the rig's scene generator and a question in the style of
one of the seed's four scenarios (Sc1 one named object, Sc2 most-X among several of one kind, Sc3
three named kinds, Sc4 everything, none named). Questions vary the property word, use synonyms and
misspellings, and sometimes ask for a kind that is not on the table. The facts are what a perfect
pipeline would report for the plan: the scene's objects of the planned kinds with their true
positions and Shore 00, and a "not found" report for each planned kind that is absent.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from schemas.analysis import AnalysisPlan, ObjectReport, PlannedObject
from schemas.base import Vector3
from services.llm.vocabulary import SYNONYMS, Vocabulary
from sim_rig.objects.catalogue import PRODUCE
from sim_rig.scene import Scene, generate

SCENARIOS = ("Sc1", "Sc2", "Sc3", "Sc4")
ADJECTIVE = {"hardness": "hard", "softness": "soft", "ripeness": "ripe"}
SUPERLATIVE = {("hardness", "most"): "hardest", ("softness", "most"): "softest", ("ripeness", "most"): "ripest",
               ("hardness", "least"): "least hard", ("ripeness", "least"): "least ripe",
               ("softness", "least"): "least soft"}
COMPARATIVE = {"hardness": "harder", "softness": "softer", "ripeness": "riper"}


@dataclass(frozen=True)
class Case:
    scenario: str
    scene: Scene
    question: str
    expected: AnalysisPlan


def misspelt(name: str, rng: np.random.Generator) -> str:
    """One typo a person makes: a doubled, dropped or swapped letter (names of 6+ letters only)."""
    i = int(rng.integers(1, len(name) - 2))
    typo = int(rng.integers(3))
    if typo == 0:
        return name[:i] + name[i] + name[i:]
    if typo == 1:
        return name[:i] + name[i + 1:]
    return name[:i] + name[i + 1] + name[i] + name[i + 2:]


class Questions:
    """Seeded question wording: the kind's name, a synonym, or a misspelling; singular or plural."""

    def __init__(self, rng: np.random.Generator, vocabulary: Vocabulary) -> None:
        self.rng, self.vocabulary = rng, vocabulary

    def name(self, kind: str, plural: bool = False) -> str:
        draw = self.rng.random()
        synonyms = [s for s in SYNONYMS.get(kind, ()) if " " not in s]
        if draw < 0.15 and synonyms:
            word = str(self.rng.choice(synonyms))
            return self.vocabulary.noun(word, 2) if plural else word
        noun = self.vocabulary.noun(kind, 2) if plural else kind  # "garlic bulbs", not "garlics"
        if draw > 0.85 and len(noun) >= 6 and " " not in noun:
            return misspelt(noun, self.rng)
        return noun

    def property(self) -> str:
        return str(self.rng.choice(list(ADJECTIVE)))

    def pick(self, options: list[str]) -> str:
        return options[int(self.rng.integers(len(options)))]


def _scene(seed: int, n: int, pool: list[str] | None = None) -> Scene:
    """A generated scene; big objects (bananas, corn) do not always fit six at a time, so retry smaller."""
    for size in range(n, 0, -1):
        try:
            return generate(seed, size, kinds=pool)
        except ValueError:
            continue
    raise RuntimeError(f"no scene for seed {seed}")


def _sc1(q: Questions, seed: int) -> tuple[Scene, str, AnalysisPlan]:
    scene = _scene(seed, int(q.rng.integers(1, 7)))
    present = [o.kind for o in scene.objects]
    absent = sorted(set(PRODUCE) - set(present))
    kind = str(q.rng.choice(absent)) if q.rng.random() < 0.2 else str(q.rng.choice(present))
    prop = q.property()
    text = q.pick([f"how {ADJECTIVE[prop]} is the {q.name(kind)}?", f"is the {q.name(kind)} {ADJECTIVE[prop]}?",
                   f"what is the {prop} of the {q.name(kind)}?"])
    return scene, text, AnalysisPlan(property=prop, intent="single", objects=[PlannedObject(kind=kind, count=1)])


def _sc2(q: Questions, seed: int) -> tuple[Scene, str, AnalysisPlan]:
    for attempt in range(50):
        pool = [str(k) for k in q.rng.choice(sorted(PRODUCE), size=2, replace=False)]
        scene = _scene(seed + 7919 * attempt, int(q.rng.integers(2, 7)), pool)
        kind, count = Counter(o.kind for o in scene.objects).most_common(1)[0]
        if count >= 2:
            break
    else:
        raise RuntimeError(f"no scene with two objects of one kind for seed {seed}")
    prop = q.property()
    end = "least" if prop != "softness" and q.rng.random() < 0.25 else "most"
    if count == 2 and end == "most" and q.rng.random() < 0.4:
        text = f"which of the two {q.name(kind, plural=True)} is {COMPARATIVE[prop]}?"
        return scene, text, AnalysisPlan(property=prop, intent="superlative", superlative="most", comparative=True,
                                         objects=[PlannedObject(kind=kind, count=2)])
    word = SUPERLATIVE[(prop, end)]
    text = q.pick([f"which {q.name(kind)} is the {word}?", f"which is the {word} {q.name(kind)}?",
                   f"which of the {q.name(kind, plural=True)} is the {word}?"])
    return scene, text, AnalysisPlan(property=prop, intent="superlative", superlative=end,  # type: ignore[arg-type]
                                     objects=[PlannedObject(kind=kind, count=None)])


def _sc3(q: Questions, seed: int) -> tuple[Scene, str, AnalysisPlan]:
    for attempt in range(50):
        scene = _scene(seed + 7919 * attempt, int(q.rng.integers(3, 7)))
        present = list(dict.fromkeys(o.kind for o in scene.objects))
        if len(present) >= 3:
            break
    else:
        raise RuntimeError(f"no scene with three kinds for seed {seed}")
    kinds = [str(k) for k in q.rng.choice(present, size=3, replace=False)]
    if q.rng.random() < 0.25:
        kinds[2] = str(q.rng.choice(sorted(set(PRODUCE) - set(present))))
    prop = q.property()
    names = [q.name(k) for k in kinds]
    text = q.pick([f"how {ADJECTIVE[prop]} are the {names[0]}, the {names[1]} and the {names[2]}?",
                   f"what is the {prop} of the {names[0]}, {names[1]} and {names[2]}?"])
    return scene, text, AnalysisPlan(property=prop, intent="multiple",
                                     objects=[PlannedObject(kind=k, count=1) for k in kinds])


def _sc4(q: Questions, seed: int) -> tuple[Scene, str, AnalysisPlan]:
    scene = _scene(seed, int(q.rng.integers(1, 7)))
    prop = q.property()
    if q.rng.random() < 0.3:
        word = SUPERLATIVE[(prop, "most")]
        return scene, f"which fruit is the {word}?", AnalysisPlan(property=prop, intent="superlative",
                                                                   superlative="most")
    text = q.pick([f"how {ADJECTIVE[prop]} is everything on the table?",
                   f"how {ADJECTIVE[prop]} are the fruits on the table?", f"what is the {prop} of all the objects?"])
    return scene, text, AnalysisPlan(property=prop, intent="all")


BUILDERS: dict[str, Callable[[Questions, int], tuple[Scene, str, AnalysisPlan]]] = {
    "Sc1": _sc1, "Sc2": _sc2, "Sc3": _sc3, "Sc4": _sc4}


def cases(n: int, seed: int = 0, vocabulary: Vocabulary | None = None) -> list[Case]:
    vocabulary = vocabulary or Vocabulary.default()
    out = []
    for i in range(n):
        scenario = SCENARIOS[i % len(SCENARIOS)]
        rng = np.random.default_rng([seed, i])
        scene, text, expected = BUILDERS[scenario](Questions(rng, vocabulary), seed * 100_003 + i)
        out.append(Case(scenario, scene, text, expected))
    return out


def facts_for(scene: Scene, plan: AnalysisPlan) -> list[ObjectReport]:
    """What a perfect pipeline reports for `plan` in `scene` (objects in base-frame metres)."""
    wanted = [o.kind for o in plan.objects]
    reports = [ObjectReport(kind=o.kind, position_base=Vector3(x=o.x, y=o.y, z=0.0), shore00=o.shore00)
               for o in scene.objects if not wanted or o.kind in wanted]
    seen = {r.kind for r in reports}
    return reports + [ObjectReport(kind=k) for k in dict.fromkeys(wanted) if k not in seen]
