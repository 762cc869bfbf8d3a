"""Typed publishers and subscribers over the topic registry."""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator
from dataclasses import dataclass
from typing import Generic, TypeVar

import zenoh
from pydantic import BaseModel

from schemas.codec import DecodeError, decode, encode
from schemas.topics import Delivery, Topic
from services.core.bridge import SampleQueue

log = logging.getLogger(__name__)

T = TypeVar("T", bound=BaseModel)


@dataclass(frozen=True)
class Received(Generic[T]):
    """A decoded message and the concrete key it arrived on (useful with wildcard subscriptions)."""

    key: str
    message: T


def _qos(delivery: Delivery) -> dict[str, object]:
    if delivery is Delivery.LATEST_WINS:
        return {"congestion_control": zenoh.CongestionControl.DROP, "reliability": zenoh.Reliability.BEST_EFFORT}
    return {"congestion_control": zenoh.CongestionControl.BLOCK, "reliability": zenoh.Reliability.RELIABLE,
            "priority": zenoh.Priority.INTERACTIVE_HIGH}


def _check_key(topic: Topic, key: str) -> None:
    if "*" in key:
        raise ValueError(f"cannot publish on a wildcard key {key}: give every placeholder of {topic.template}")


def _check_type(topic: Topic, message: BaseModel) -> None:
    if not isinstance(message, topic.model):
        raise TypeError(f"{topic.name} carries {topic.model.__name__}, not {type(message).__name__}")


def put_once(session: zenoh.Session, topic: Topic[T], key: str, message: T) -> None:
    """Publish one message without declaring a publisher (for keys used once, like a job's events)."""
    _check_key(topic, key)
    _check_type(topic, message)
    qos = _qos(topic.delivery)
    qos.pop("reliability")  # a session-level put takes the transport's reliability
    session.put(key, encode(message), **qos)


class Publisher(Generic[T]):
    """Publishes one topic on one concrete key. `put` checks the message type before encoding."""

    def __init__(self, session: zenoh.Session, topic: Topic[T], key: str) -> None:
        _check_key(topic, key)
        self.topic = topic
        self.key = key
        self._publisher = session.declare_publisher(key, **_qos(topic.delivery))
        self.sent = 0

    def put(self, message: T) -> None:
        """Send one message. Latest-wins never blocks; never-drop blocks only while Zenoh's queue is full."""
        _check_type(self.topic, message)
        self._publisher.put(encode(message))
        self.sent += 1

    @property
    def has_subscribers(self) -> bool:
        """True when at least one subscriber matches this key (Zenoh matching status)."""
        return bool(self._publisher.matching_status.matching)

    def close(self) -> None:
        try:
            self._publisher.undeclare()
        except zenoh.ZError:
            pass  # session already closed


class Subscriber(Generic[T]):
    """An async iterator of decoded messages. Malformed payloads are logged, counted and skipped.

    Decoding happens when the consumer takes a message, so frames a latest-wins queue drops are never
    decoded. A never-drop subscriber that falls `capacity` messages behind raises `SubscriberOverrun`
    at the gap, then goes on.
    """

    def __init__(self, session: zenoh.Session, topic: Topic[T], key: str, loop, capacity: int) -> None:
        self.topic = topic
        self.key = key
        self.malformed = 0
        self._queue: SampleQueue[zenoh.Sample] = SampleQueue(
            loop, capacity, drop_oldest=topic.delivery is Delivery.LATEST_WINS, name=key)
        # indirect=False: run on Zenoh's own thread; the callback only appends under a lock, and the
        # default (a Python thread hop per sample) costs ~150 µs per message.
        self._sub = session.declare_subscriber(
            key, zenoh.handlers.Callback(self._queue.callback, self._queue.close, indirect=False))

    @property
    def dropped(self) -> int:
        return self._queue.dropped

    @property
    def received(self) -> int:
        return self._queue.received

    @property
    def lost(self) -> int:
        return self._queue.lost

    def _decode(self, sample: zenoh.Sample) -> Received[T] | None:
        key = str(sample.key_expr)
        try:
            return Received(key, decode(sample.payload.to_bytes(), self.topic.model))
        except DecodeError as exc:
            self.malformed += 1
            log.warning("dropped a malformed message", extra={"key": key, "error": str(exc)})
            return None

    def try_recv(self) -> T | None:
        """The next waiting message without waiting, or None."""
        while (sample := self._queue.try_get()) is not None:
            if (received := self._decode(sample)) is not None:
                return received.message
        return None

    async def recv_received(self) -> Received[T] | None:
        """The next message with its key, or None once the subscriber is closed."""
        while True:
            sample = await self._queue.get()
            if sample is None:
                return None
            if (received := self._decode(sample)) is not None:
                return received

    async def recv(self) -> T | None:
        received = await self.recv_received()
        return received.message if received else None

    async def __aiter__(self) -> AsyncIterator[T]:
        while (received := await self.recv_received()) is not None:
            yield received.message

    async def arrivals(self) -> AsyncIterator[str]:
        """The key of each message as it arrives, undecoded: for a watcher that needs when, not what (a
        camera frame is ~2 MB to copy out of Zenoh and check)."""
        while (sample := await self._queue.get()) is not None:
            yield str(sample.key_expr)

    async def with_keys(self) -> AsyncIterator[Received[T]]:
        while (received := await self.recv_received()) is not None:
            yield received

    def close(self) -> None:
        try:
            self._sub.undeclare()
        except zenoh.ZError:
            pass  # session already closed
        self._queue.close()
