"""Jobs run by the orchestrator and the events they emit."""

from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from pydantic import Field

from schemas.analysis import AnalysisAnswer, AnalysisRequest
from schemas.base import KEY_CHUNK, Message

JobState = Literal["queued", "running", "succeeded", "failed", "cancelled"]
TERMINAL_STATES: frozenset[str] = frozenset({"succeeded", "failed", "cancelled"})


class JobError(Message):
    code: str
    message: str


class JobStatus(Message):
    job_id: str
    kind: Literal["analyze"] = "analyze"
    state: JobState
    request: AnalysisRequest
    created_at: datetime
    updated_at: datetime
    stage: str | None = Field(None, description="the pipeline stage now running")
    progress: float = Field(0.0, ge=0.0, le=1.0)
    answer: AnalysisAnswer | None = None
    error: JobError | None = None
    last_event_seq: int = Field(-1, ge=-1, description="seq of the newest event emitted for this job")


class JobEvent(Message):
    job_id: str
    seq: int = Field(ge=0, description="per job, starts at 0, no gaps")
    at: datetime
    state: JobState
    stage: str | None = None
    progress: float = Field(0.0, ge=0.0, le=1.0)
    message: str = ""
    data: dict[str, Any] = Field(default_factory=dict)


class JobSubmitted(Message):
    job_id: str
    state: JobState


class JobQuery(Message):
    job_id: str = Field(pattern=KEY_CHUNK)


class JobListQuery(Message):
    limit: int = Field(50, ge=1, le=1000, description="newest first")


class JobList(Message):
    jobs: list[JobStatus]
