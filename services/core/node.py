"""`Node`: one service instance on the bus — its session, liveliness token, health answer, and the
typed publishers, subscribers, responders and calls it makes. Everything it declares it closes.
"""

from __future__ import annotations

import asyncio
import logging
import os
import socket
import time
from collections.abc import AsyncIterator, Callable
from typing import Any, TypeVar

import zenoh
from pydantic import BaseModel

from schemas.health import HealthQuery, HealthState, ServiceHealth
from schemas.topics import HEALTH, Query, Topic, alive_key, parse_alive_key
from services.core import rpc
from services.core.errors import ServiceError
from services.core.pubsub import Publisher, Subscriber, put_once
from services.core.session import open_session
from services.core.settings import CoreSettings

log = logging.getLogger(__name__)

T = TypeVar("T", bound=BaseModel)
Req = TypeVar("Req", bound=BaseModel)
Rep = TypeVar("Rep", bound=BaseModel)

VERSION = "0.1.0"
HealthCheck = Callable[[], tuple[HealthState, dict[str, Any]]]


class Node:
    def __init__(self, service: str, settings: CoreSettings | None = None, *,
                 loop: asyncio.AbstractEventLoop | None = None, announce: bool = True) -> None:
        """`announce=False` defers the liveliness token and health answer to `announce()`; a node that
        never announces is a client only (the CLI, the launcher) and never shows up as a service."""
        self.service = service
        self.settings = settings or CoreSettings()
        self.robot = self.settings.robot_id
        self.instance = self.settings.instance
        self.loop = loop or asyncio.get_running_loop()
        self.started_at = time.time()
        self._closables: list[Any] = []
        self._health_check: HealthCheck | None = None
        self._token: zenoh.LivelinessToken | None = None
        self.session: zenoh.Session = open_session(self.settings)
        if announce:
            try:
                self.announce()
            except BaseException:
                self.session.close()
                raise
        log.info("node up", extra={"robot": self.robot, "endpoints": self.settings.zenoh_connect})

    def announce(self) -> None:
        """Declare the liveliness token and start answering health: from now on the service counts as up."""
        if self._token is not None:
            return
        self.serve(HEALTH, self._answer_health, service=self.service, instance=self.instance)
        self._token = self.session.liveliness().declare_token(alive_key(self.robot, self.service, self.instance))

    # --- pub/sub -------------------------------------------------------------------------------------
    def publisher(self, topic: Topic[T], **params: str) -> Publisher[T]:
        pub = Publisher(self.session, topic, topic.key(self.robot, **params))
        self._closables.append(pub)
        return pub

    def put(self, topic: Topic[T], message: T, **params: str) -> None:
        """Publish one message on a key used rarely (no publisher kept)."""
        put_once(self.session, topic, topic.key(self.robot, **params), message)

    def subscribe(self, topic: Topic[T], *, capacity: int | None = None, robot: str | None = None,
                  **params: str) -> Subscriber[T]:
        """Subscribe to a topic; placeholders left out match every instance (`*`).

        Capacity defaults to 1 for latest-wins (only the newest matters) and 10 000 for never-drop.
        """
        if capacity is None:
            capacity = 1 if topic.delivery.value == "latest-wins" else 10_000
        sub = Subscriber(self.session, topic, topic.key(robot or self.robot, **params), self.loop, capacity)
        self._closables.append(sub)
        return sub

    # --- request/reply -------------------------------------------------------------------------------
    def serve(self, query: Query[Req, Rep], handler: rpc.Handler, **params: str) -> rpc.Responder[Req, Rep]:
        responder = rpc.Responder(self.session, query, query.key(self.robot, **params), handler, self.loop,
                                  self.service)
        self._closables.append(responder)
        return responder

    async def call(self, query: Query[Req, Rep], request: Req, *, timeout: float | None = None,
                   **params: str) -> Rep:
        """Ask one responder. Raises `ServiceError` subclasses: `RequestTimeout`, `ServiceUnavailable`, …"""
        return await rpc.request(self.session, query, query.key(self.robot, **params), request, timeout)

    async def call_all(self, query: Query[Req, Rep], request: Req, *, timeout: float | None = None,
                       **params: str) -> list[tuple[str, Rep | ServiceError]]:
        """Ask every matching responder; one (key, reply or error) per answer."""
        return await rpc.gather(self.session, query, query.key(self.robot, **params), request, timeout)

    # --- health and discovery ------------------------------------------------------------------------
    def set_health_check(self, check: HealthCheck) -> None:
        """`check()` returns (state, details) for every health query; keep it fast and non-blocking."""
        self._health_check = check

    def health(self) -> ServiceHealth:
        state: HealthState = "ok"
        details: dict[str, Any] = {}
        if self._health_check is not None:
            try:
                state, details = self._health_check()
            except Exception as exc:  # a broken check is itself a health fact
                state, details = "failing", {"error": f"{type(exc).__name__}: {exc}"}
        return ServiceHealth(service=self.service, instance=self.instance, state=state, pid=os.getpid(),
                             host=socket.gethostname(), started_at=self.started_at,
                             uptime_s=time.time() - self.started_at, version=VERSION, details=details)

    def _answer_health(self, _: HealthQuery) -> ServiceHealth:
        return self.health()  # a plain function: answered on the loop without a task

    async def alive(self, service: str = "*", timeout: float = 1.0) -> list[tuple[str, str]]:
        """(service, instance) of every live token on this robot, from Zenoh liveliness."""
        key = alive_key(self.robot, service)
        replies = await asyncio.to_thread(lambda: list(self.session.liveliness().get(key, timeout=timeout)))
        found = set()
        for reply in replies:
            if reply.ok is not None:
                _, svc, inst = parse_alive_key(str(reply.ok.key_expr))
                found.add((svc, inst))
        return sorted(found)

    async def watch_alive(self, service: str = "*") -> AsyncIterator[tuple[bool, str, str]]:
        """Yields (alive, service, instance) for every token already up, then for each change."""
        queue: asyncio.Queue[tuple[bool, str, str]] = asyncio.Queue()

        def on_sample(sample: zenoh.Sample) -> None:
            _, svc, inst = parse_alive_key(str(sample.key_expr))
            event = (sample.kind == zenoh.SampleKind.PUT, svc, inst)
            self.loop.call_soon_threadsafe(queue.put_nowait, event)

        sub = self.session.liveliness().declare_subscriber(alive_key(self.robot, service),
                                                           zenoh.handlers.Callback(on_sample, indirect=False),
                                                           history=True)
        try:
            while True:
                yield await queue.get()
        finally:
            try:
                sub.undeclare()
            except zenoh.ZError:
                pass

    # --- lifecycle -----------------------------------------------------------------------------------
    def release(self, item: Any) -> None:
        """Close one publisher, subscriber or responder made by this node before the node closes."""
        if item in self._closables:
            self._closables.remove(item)
        item.close()

    def close(self) -> None:
        """Undeclare everything and close the session (an open session keeps a process alive)."""
        if self.session.is_closed():
            return
        for item in reversed(self._closables):
            try:
                item.close()
            except Exception:  # closing must go on for the rest
                log.exception("close failed", extra={"item": repr(item)})
        if self._token is not None:
            try:
                self._token.undeclare()
            except zenoh.ZError:
                pass
        try:
            self.session.close()
        except zenoh.ZError as exc:  # e.g. a close that timed out: the process is ending anyway
            log.warning("session close failed", extra={"error": str(exc)})
        log.info("node closed")

    async def __aenter__(self) -> Node:
        return self

    async def __aexit__(self, *exc: object) -> None:
        self.close()
