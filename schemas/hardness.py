"""Hardness estimation: a press sequence in, Shore 00 out."""

from __future__ import annotations

from pydantic import Field

from schemas.arm import PressSequence
from schemas.base import Message


class HardnessRequest(Message):
    press: PressSequence
    model_id: str | None = Field(None, description="None: the service's default model")


class HardnessResult(Message):
    shore00: float = Field(description="estimated Shore 00 hardness")
    uncertainty: float = Field(ge=0.0, description="one standard deviation of the MC-dropout draws, Shore 00: the "
                               "model's own doubt, not its error (the shipped model says ~1 where its RMSE on "
                               "held-out rig presses is ~4.6; see its model card)")
    model_id: str
    inference_ms: float = Field(0.0, ge=0.0)
