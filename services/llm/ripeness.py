"""What a Shore 00 value says about one kind: ripe, firmer or softer than ideal, or its stage.

The ideal (ripe) range is the seed's for banana (60–75) and lime and lemon (65–80) (appendix C rule
2), and otherwise the catalogue's "ripe" stage band. Kinds without a ripe stage (potato, carrot,
orange, …) are described by their nearest catalogue stage ("fresh", "old"). Reference objects and
unknown kinds get no interpretation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from sim_rig.objects.catalogue import PRODUCE, Kind

SEED_IDEAL_RANGES: dict[str, tuple[float, float]] = {"banana": (60.0, 75.0), "lime": (65.0, 80.0),
                                                      "lemon": (65.0, 80.0)}

Verdict = Literal["ripe", "firmer than ideal", "softer than ideal"]


@dataclass(frozen=True)
class Ripeness:
    stage: str  # the nearest catalogue stage: "unripe", "ripe", "overripe", "fresh", "old", …
    verdict: Verdict | None  # None: the kind has no ideal ripe range

    @property
    def label(self) -> str:
        """Short words for the answer: "ripe", "firmer than ideal, unripe", "fresh"."""
        if self.verdict is None or self.verdict == "ripe":
            return self.stage if self.verdict is None else "ripe"
        redundant = self.stage == "ripe" or self.stage in self.verdict  # "firmer than ideal, firm"
        return self.verdict if redundant else f"{self.verdict}, {self.stage}"

    @property
    def is_ripe(self) -> bool:
        return self.verdict == "ripe"


def ideal_range(kind: str) -> tuple[float, float] | None:
    if kind in SEED_IDEAL_RANGES:
        return SEED_IDEAL_RANGES[kind]
    produce = PRODUCE.get(kind)
    ripe = next((s for s in produce.stages if s.name == "ripe"), None) if produce else None
    return ripe.shore00 if ripe else None


def nearest_stage(produce: Kind, shore00: float) -> str:
    def distance(band: tuple[float, float]) -> float:
        return max(band[0] - shore00, 0.0, shore00 - band[1])

    return min(produce.stages, key=lambda s: distance(s.shore00)).name


def interpret(kind: str, shore00: float) -> Ripeness | None:
    produce = PRODUCE.get(kind)
    if produce is None:
        return None
    band = ideal_range(kind)
    verdict: Verdict | None = None
    if band is not None:
        verdict = "firmer than ideal" if shore00 > band[1] else "softer than ideal" if shore00 < band[0] else "ripe"
    # Just outside the ideal range but nearest the ripe band, the stage stays "ripe": "firmer than ideal".
    return Ripeness("ripe" if verdict == "ripe" else nearest_stage(produce, shore00), verdict)
