"""Service health: what each instance answers on its health key."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from schemas.base import Message

HealthState = Literal["ok", "degraded", "failing"]


class HealthQuery(Message):
    pass


class ServiceHealth(Message):
    service: str
    instance: str
    state: HealthState = "ok"
    pid: int
    host: str
    started_at: float = Field(description="Unix seconds")
    uptime_s: float = Field(ge=0.0)
    version: str
    details: dict[str, Any] = Field(default_factory=dict)
