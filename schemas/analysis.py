"""A person's question, the plan parsed from it, and the answer."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from schemas.base import KEY_CHUNK, Message, Vector3

Property = Literal["hardness", "softness", "ripeness"]
# single: one named object; superlative: which one is the most/least <property> (or a comparison of
# two); multiple: several named objects or kinds; all: nothing named, everything in the scene.
Intent = Literal["single", "superlative", "multiple", "all"]


class AnalysisRequest(Message):
    """What `/analyze` accepts."""

    text: str = Field(min_length=1, max_length=2000, description="the question in plain language")
    camera: str = Field("table", pattern=KEY_CHUNK, description="which camera looks for the objects")


class PlannedObject(Message):
    kind: str = Field(min_length=1)
    count: int | None = Field(None, ge=1, description="None: every one in view")


class AnalysisPlan(Message):
    property: Property = Field(description="the property as the person named it")
    intent: Intent
    objects: list[PlannedObject] = Field(default_factory=list, description="empty: everything in the scene")
    superlative: Literal["most", "least"] | None = Field(
        None, description="which end of `property`: 'softest' → softness most, 'least ripe' → ripeness least")
    comparative: bool = Field(False, description="asked as a comparison ('which is harder?', 'riper')")


class ParseRejection(Message):
    """Why a text gave no plan: the `details` of the typed error `llm.parse` answers with."""

    reason: Literal["not_a_request", "unknown_object"]
    unknown: list[str] = Field(default_factory=list, description="the words taken for objects not known")
    known: list[str] = Field(default_factory=list, description="every object kind the robot knows")
    help: str = Field(description="what the robot can be asked, with examples")


class ObjectReport(Message):
    kind: str
    position_base: Vector3 | None = Field(None, description="metres, robot base frame: the detection's top, or its "
                                          "centroid where the two lie over 25 mm apart (a long object) or there "
                                          "is no top; None when not found")
    shore00: float | None = None
    uncertainty: float | None = None
    ripeness: str | None = None
    region: str | None = Field(None, description="e.g. 'front left', from the base-frame position")
    score: float | None = Field(None, ge=0.0, le=1.0, description="the detection's confidence")
    error: str | None = Field(None, description="why a found object has no measurement (probe or model failed)")


class StageTimes(Message):
    """Seconds per pipeline stage, the breakdown of the TactEx paper's Table 4."""

    centroid_s: float = Field(0.0, ge=0.0, description="segmentation and 3-D centroids")
    tactile_collection_s: float = Field(0.0, ge=0.0, description="probes: hover, descend, press frames, retract")
    movement_s: float = Field(0.0, ge=0.0, description="arm travel between objects and home")
    tactile_prediction_s: float = Field(0.0, ge=0.0, description="hardness models (each runs while the arm moves "
                                        "on, so in wall time it overlaps movement and the stages add up to more "
                                        "than the total)")
    rest_s: float = Field(0.0, ge=0.0, description="parsing, answer writing, messaging")
    total_s: float = Field(0.0, ge=0.0)


class PipelineTimings(Message):
    """`wall`: what the job took here. `robot`: what it would take a real robot — the arm stages in
    simulated (robot) time, the compute stages as measured."""

    wall: StageTimes
    robot: StageTimes
    objects_pressed: int = Field(0, ge=0)


class AnalysisAnswer(Message):
    text: str
    plan: AnalysisPlan
    objects: list[ObjectReport]
    backend: str = Field(description="which answer generator wrote `text`")
    fallback_reason: str | None = Field(
        None, description="why the configured backend's text was replaced by the embedded one")
    timings: PipelineTimings | None = Field(None, description="filled in by the orchestrator")


class AnswerRequest(Message):
    """The facts the answer generator writes its paragraph from."""

    question: str
    plan: AnalysisPlan
    objects: list[ObjectReport]
