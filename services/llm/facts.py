"""The facts an answer is written from: each reported object with its region, value and ripeness."""

from __future__ import annotations

from dataclasses import dataclass

from schemas.analysis import ObjectReport
from services.llm.regions import Region, region_of
from services.llm.ripeness import Ripeness, interpret


@dataclass(frozen=True)
class Fact:
    index: int  # position in the request's object list
    report: ObjectReport
    region: Region | None  # None: not found
    ripeness: Ripeness | None

    @property
    def kind(self) -> str:
        return self.report.kind

    @property
    def found(self) -> bool:
        return self.region is not None

    @property
    def shore00(self) -> float:
        if self.report.shore00 is None:
            raise ValueError(f"{self.kind} has no measurement")
        return self.report.shore00

    @property
    def x_mm(self) -> float:
        return round(self.report.position_base.x * 1000, 3) if self.report.position_base else 0.0

    @property
    def y_mm(self) -> float:
        return round(self.report.position_base.y * 1000, 3) if self.report.position_base else 0.0


def measured(report: ObjectReport) -> bool:
    """Found and pressed. A Shore 00 of 0 means "not found", as in the seed's answer rules (rule 8)."""
    return report.position_base is not None and report.shore00 is not None and report.shore00 > 0


def facts_of(reports: list[ObjectReport]) -> list[Fact]:
    facts = []
    for i, report in enumerate(reports):
        if measured(report):
            assert report.position_base is not None and report.shore00 is not None
            facts.append(Fact(i, report, region_of(report.position_base), interpret(report.kind, report.shore00)))
        else:
            facts.append(Fact(i, report, None, None))
    return facts


def enriched(facts: list[Fact]) -> list[ObjectReport]:
    """The reports as the answer returns them: region and ripeness filled in where measured."""
    return [f.report.model_copy(update={"region": f.region.name, "ripeness": f.ripeness.label if f.ripeness else None})
            if f.region else f.report for f in facts]
