"""Typed request/reply over Zenoh queryables: `Responder` serves a `Query`, `request` calls one.

Every call has a timeout. A handler answers a reply model or raises a `ServiceError`; either way the
caller gets a typed result: the reply, or the same error class (never a hang, never a stack trace).
"""

from __future__ import annotations

import asyncio
import logging
import time
import types
from collections.abc import Awaitable, Callable, Coroutine, Generator
from typing import Any, Generic, TypeVar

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

Handler = Callable[[Req], Awaitable[Rep]]


@types.coroutine
def _resume(coro: Coroutine[Any, Any, None], pending: Any) -> Generator[Any, Any, None]:
    """Continue a coroutine that was started by hand and suspended on `pending`, inside a Task."""
    while True:
        try:
            yield pending  # the Task waits on what the coroutine waits on
        except BaseException as exc:  # e.g. cancellation: deliver it to the coroutine
            try:
                pending = coro.throw(exc)
            except StopIteration:
                return
            continue
        try:
            pending = coro.send(None)
        except StopIteration:
            return


class Responder(Generic[Req, Rep]):
    """Declares a queryable; each query runs `handler` as a task on the event loop."""

    def __init__(self, session: zenoh.Session, query: Query[Req, Rep], key: str, handler: Handler,
                 loop: asyncio.AbstractEventLoop, service: str) -> None:
        if "*" in key:
            raise ValueError(f"cannot serve a wildcard key {key}: give every placeholder of {query.template}")
        self.query, self.key, self.handler, self.loop, self.service = query, key, handler, loop, service
        self._tasks: set[asyncio.Task] = set()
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
        # Start the handler eagerly: one that never awaits (health, lookups) answers right here,
        # without a task and another loop pass (Python 3.11 has no eager task factory).
        coro = self._answer(zquery, payload)
        try:
            pending = coro.send(None)
        except StopIteration:
            return
        task = self.loop.create_task(_resume(coro, pending))
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def _answer(self, zquery: zenoh.Query, payload: bytes) -> None:
        try:
            try:
                request = decode(payload, self.query.request)
            except DecodeError as exc:
                raise BadRequest(str(exc)) from exc
            reply = await self.handler(request)
            if not isinstance(reply, self.query.reply):
                raise InternalError(f"handler returned {type(reply).__name__}, not {self.query.reply.__name__}")
            zquery.reply(self.key, encode(reply))
        except ServiceError as exc:
            zquery.reply_err(encode(exc.to_reply(self.service)))
        except asyncio.CancelledError:
            zquery.reply_err(encode(ErrorReply(code="cancelled", message="service stopping", service=self.service)))
            raise
        except Exception as exc:  # a bug in the handler: log it here, answer a typed error there
            log.exception("handler failed", extra={"query": self.query.name})
            zquery.reply_err(encode(InternalError(f"{type(exc).__name__}: {exc}").to_reply(self.service)))
        finally:
            self.served += 1
            zquery.drop()

    def close(self) -> None:
        for task in list(self._tasks):
            task.cancel()
        try:
            self._queryable.undeclare()
        except zenoh.ZError:
            pass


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
            return "", RequestTimeout("no reply in time")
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
        if not isinstance(result, RequestTimeout):
            raise result
    waited = time.monotonic() - started
    if replies:
        raise RequestTimeout(f"{query.name} on {key} did not answer within {waited:.2f} s")
    raise ServiceUnavailable(f"no service answers {query.name} on {key}")
