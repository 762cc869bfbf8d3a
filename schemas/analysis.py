"""A person's question, the plan parsed from it, and the answer."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from schemas.base import KEY_CHUNK, Message, Vector3

Property = Literal["hardness", "softness", "ripeness"]
Intent = Literal["single", "most", "several", "all"]


class AnalysisRequest(Message):
    """What `/analyze` accepts."""

    text: str = Field(min_length=1, max_length=2000, description="the question in plain language")
    camera: str = Field("table", pattern=KEY_CHUNK, description="which camera looks for the objects")


class PlannedObject(Message):
    kind: str = Field(min_length=1)
    count: int | None = Field(None, ge=1, description="None: every one in view")


class AnalysisPlan(Message):
    property: Property
    intent: Intent
    objects: list[PlannedObject] = Field(default_factory=list, description="empty: everything in the scene")
    superlative: Literal["most", "least"] | None = None


class ObjectReport(Message):
    kind: str
    position_base: Vector3 | None = Field(None, description="metres, robot base frame; None when not found")
    shore00: float | None = None
    uncertainty: float | None = None
    ripeness: str | None = None
    region: str | None = Field(None, description="e.g. 'front left', from the base-frame position")


class AnalysisAnswer(Message):
    text: str
    plan: AnalysisPlan
    objects: list[ObjectReport]
    backend: str = Field(description="which answer generator wrote `text`")


class AnswerRequest(Message):
    """The facts the answer generator writes its paragraph from."""

    question: str
    plan: AnalysisPlan
    objects: list[ObjectReport]
