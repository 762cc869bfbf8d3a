"""Typed errors of request/reply. A handler raises one; the caller gets the same class back."""

from __future__ import annotations

from typing import Any, ClassVar

from schemas.errors import ErrorCode, ErrorReply


class ServiceError(Exception):
    """Base of every error that crosses the bus. `code` says what kind of failure it is."""

    code: ClassVar[ErrorCode] = "internal"
    _by_code: ClassVar[dict[str, type[ServiceError]]] = {}

    def __init__(self, message: str, *, service: str = "", details: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.service = service
        self.details = details or {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        ServiceError._by_code.setdefault(cls.code, cls)

    def to_reply(self, service: str = "") -> ErrorReply:
        return ErrorReply(code=self.code, message=self.message, service=self.service or service,
                          details=self.details)

    @classmethod
    def from_reply(cls, reply: ErrorReply) -> ServiceError:
        error_cls = cls._by_code.get(reply.code, InternalError)
        return error_cls(reply.message, service=reply.service, details=reply.details)

    def __str__(self) -> str:
        where = f"{self.service}: " if self.service else ""
        return f"[{self.code}] {where}{self.message}"


class BadRequest(ServiceError):
    code = "bad_request"


class NotFound(ServiceError):
    code = "not_found"


class Conflict(ServiceError):
    code = "conflict"


class ServiceUnavailable(ServiceError):
    code = "unavailable"


class RequestTimeout(ServiceError):
    code = "timeout"


class Cancelled(ServiceError):
    code = "cancelled"


class InternalError(ServiceError):
    code = "internal"


ServiceError._by_code["internal"] = InternalError
