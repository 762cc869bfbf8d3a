"""The typed error reply every request/reply call may answer with."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from schemas.base import Message

ErrorCode = Literal[
    "bad_request",  # the request did not validate
    "not_found",  # the thing asked for does not exist
    "conflict",  # the request is valid but not now (e.g. arm busy, job already finished)
    "unavailable",  # a dependency is down
    "timeout",  # the handler ran out of time
    "cancelled",
    "internal",  # a bug: the handler raised something unexpected
]


class ErrorReply(Message):
    code: ErrorCode
    message: str
    service: str = ""
    details: dict[str, Any] = Field(default_factory=dict)
