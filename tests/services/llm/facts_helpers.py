"""Building facts for the llm tests: reports in base-frame millimetres, as the seed's rules state them."""

from __future__ import annotations

from schemas.analysis import AnswerRequest, ObjectReport
from schemas.base import Vector3
from services.llm.parser import Parser

PARSER = Parser()


def seen(kind: str, x_mm: float, y_mm: float, shore00: float) -> ObjectReport:
    return ObjectReport(kind=kind, position_base=Vector3(x=x_mm / 1000, y=y_mm / 1000, z=0.02), shore00=shore00)


def missing(kind: str) -> ObjectReport:
    return ObjectReport(kind=kind)


def request(question: str, *reports: ObjectReport) -> AnswerRequest:
    return AnswerRequest(question=question, plan=PARSER.parse(question), objects=list(reports))
