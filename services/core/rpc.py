"""Typed request/reply over Zenoh queryables: `Responder` serves a `Query`, `request` calls one.

Every call has a timeout. A handler answers a reply model or raises a `ServiceError`; either way the
caller gets a typed result: the reply, or the same error class (never a hang, never a stack trace).
"""

from __future__ import annotations

import asyncio
import contextlib
import inspect
import logging
import time
from collections.abc import Awaitable, Callable
from typing import Generic, TypeVar

import zenoh
from pydantic import BaseModel

from schemas.codec import DecodeError, decode, encode
from schemas.errors import ErrorReply
from schemas.topics import Query
from services.core.errors import (
    BadRequest,
    InternalError,
    RequestTimeout,
    ServiceError,
    ServiceUnavailable,
)

log = logging.getLogger(__name__)

Req = TypeVar("Req", bound=BaseModel)
Rep = TypeVar("Rep", bound=BaseModel)

Handler = Callable[[Req], Awaitable[Rep]] | Callable[[Req], Rep]


class _Answer:
    """One query waiting for its reply. Replies exactly once, then releases the query."""

    __slots__ = ("zquery", "key", "service", "done")

    def __init__(self, zquery: zenoh.Query, key: str, service: str) -> None:
        self.zquery, self.key, self.service, self.done = zquery, key, service, False

    def reply(self, reply: BaseModel) -> None:
        if not self.done:
            self.done = True
            self.zquery.reply(self.key, encode(reply))
            self.zquery.drop()

    def error(self, error: ServiceError) -> None:
        if not self.done:
            self.done = True
            self.zquery.reply_err(encode(error.to_reply(self.service)))
            self.zquery.drop()


class Responder(Generic[Req, Rep]):
    """Declares a queryable. An async handler runs as a task per query; a plain function (for answers
    that never wait, like health) runs right on the loop, without a task."""

    def __init__(self, session: zenoh.Session, query: Query[Req, Rep], key: str, handler: Handler,
                 loop: asyncio.AbstractEventLoop, service: str) -> None:
        if "*" in key:
            raise ValueError(f"cannot serve a wildcard key {key}: give every placeholder of {query.template}")
        self.query, self.key, self.handler, self.loop, self.service = query, key, handler, loop, service
        self._is_async = inspect.iscoroutinefunction(handler)
        self._pending: dict[asyncio.Task, _Answer] = {}
        # indirect=False: the callback only hands the query to the loop (see bridge.py)
        self._queryable = session.declare_queryable(key, zenoh.handlers.Callback(self._on_query, indirect=False))
        self.served = 0

    def _on_query(self, zquery: zenoh.Query) -> None:
        # Zenoh thread: only copy the payload out and hand over to the loop.
        payload = zquery.payload.to_bytes() if zquery.payload is not None else b""
        try:
            self.loop.call_soon_threadsafe(self._start, zquery, payload)
        except RuntimeError:
            pass  # loop closed: the service is stopping; the caller times out or sees no responder

    def _start(self, zquery: zenoh.Query, payload: bytes) -> None:
        answer = _Answer(zquery, self.key, self.service)
        self.served += 1
        try:
            try:
                request = decode(payload, self.query.request)
            except DecodeError as exc:
                raise BadRequest(str(exc)) from exc
            if self._is_async:
                task = self.loop.create_task(self._answer_later(answer, request))
                self._pending[task] = answer
                task.add_done_callback(self._pending.pop)
                return
            self._check(answer, self.handler(request))
        except ServiceError as exc:
            answer.error(exc)
        except Exception as exc:  # a bug in the handler: log it here, answer a typed error there
            self._internal(answer, exc)

    async def _answer_later(self, answer: _Answer, request: Req) -> None:
        try:
            self._check(answer, await self.handler(request))
        except ServiceError as exc:
            answer.error(exc)
        except Exception as exc:
            self._internal(answer, exc)
        # CancelledError propagates: `close()` has already answered this query

    def _check(self, answer: _Answer, reply: object) -> None:
        if not isinstance(reply, self.query.reply):
            raise InternalError(f"handler returned {type(reply).__name__}, not {self.query.reply.__name__}")
        answer.reply(reply)

    def _internal(self, answer: _Answer, exc: Exception) -> None:
        log.exception("handler failed", extra={"query": self.query.name}, exc_info=exc)
        answer.error(InternalError(f"{type(exc).__name__}: {exc}"))

    def close(self) -> None:
        """Answer every query still in progress (the service is stopping), then undeclare."""
        for task, answer in list(self._pending.items()):
            task.cancel()
            with contextlib.suppress(zenoh.ZError):
                answer.error(ServiceUnavailable(f"{self.service} is stopping", service=self.service))
        with contextlib.suppress(zenoh.ZError):
            self._queryable.undeclare()


class _NoReplyInTime(RequestTimeout):
    """Zenoh ended the query at its timeout (as opposed to a responder answering a typed timeout)."""


def _decode_reply(reply: zenoh.Reply, model: type[Rep]) -> tuple[str, Rep | ServiceError]:
    if reply.ok is not None:
        key = str(reply.ok.key_expr)
        try:
            return key, decode(reply.ok.payload.to_bytes(), model)
        except DecodeError as exc:
            return key, InternalError(f"undecodable reply: {exc}")
    payload = reply.err.payload.to_bytes()
    try:
        return "", ServiceError.from_reply(decode(payload, ErrorReply))
    except DecodeError:
        # Zenoh's own errors (e.g. b"Timeout") are plain bytes.
        text = payload.decode(errors="replace")
        if text.lower() == "timeout":
            return "", _NoReplyInTime("no reply in time")
        return "", InternalError(text)


async def gather(session: zenoh.Session, query: Query[Req, Rep], key: str, request: Req,
                 timeout: float | None, first_ok: bool = False) -> list[tuple[str, Rep | ServiceError]]:
    """Send one request and collect every reply (one per matching responder) until done or timeout.

    With `first_ok`, return as soon as one successful reply arrives.
    """
    if not isinstance(request, query.request):
        raise TypeError(f"{query.name} takes {query.request.__name__}, not {type(request).__name__}")
    timeout = query.timeout_s if timeout is None else timeout
    loop = asyncio.get_running_loop()
    done = loop.create_future()
    replies: list[zenoh.Reply] = []

    def finish() -> None:
        if not done.done():
            done.set_result(None)

    def add(reply: zenoh.Reply) -> None:
        replies.append(reply)
        if first_ok and reply.ok is not None:
            finish()

    def on_reply(reply: zenoh.Reply) -> None:
        loop.call_soon_threadsafe(add, reply)

    def on_done() -> None:
        loop.call_soon_threadsafe(finish)

    # indirect=False: the default starts a Python thread per request (~140 µs); these callbacks only
    # hand over to the loop.
    session.get(key, zenoh.handlers.Callback(on_reply, on_done, indirect=False), payload=encode(request),
                timeout=timeout, consolidation=zenoh.ConsolidationMode.NONE)
    # Zenoh ends the query itself at `timeout`; this guard only covers a lost finalisation, and is
    # cheaper than wrapping `done` in asyncio.wait_for on every call.
    guard = loop.call_later(timeout + 1.0, finish)
    try:
        await done
    finally:
        guard.cancel()
    return [_decode_reply(r, query.reply) for r in replies]


async def request(session: zenoh.Session, query: Query[Req, Rep], key: str, request: Req,
                  timeout: float | None) -> Rep:
    """Call one responder: its reply, or a `ServiceError` (timeout, unavailable, or the handler's)."""
    started = time.monotonic()
    replies = await gather(session, query, key, request, timeout, first_ok=True)
    for _, result in replies:
        if not isinstance(result, ServiceError):
            return result
    for _, result in replies:
        if not isinstance(result, _NoReplyInTime):  # the responder's own typed error, timeouts included
            raise result
    waited = time.monotonic() - started
    if replies:
        raise RequestTimeout(f"{query.name} on {key} did not answer within {waited:.2f} s")
    raise ServiceUnavailable(f"no service answers {query.name} on {key}")
