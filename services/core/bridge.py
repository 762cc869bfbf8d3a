"""The asyncio bridge: hands Zenoh samples (delivered on Zenoh's threads) to an event loop.

`SampleQueue` is filled by a Zenoh callback and drained by a coroutine. The callback only takes a
lock, appends, and — when no wake-up is already pending — schedules one `call_soon_threadsafe`. It
never blocks, so one slow consumer can never stall the Zenoh session's other subscriptions, replies
or liveliness (Zenoh runs every callback of a session on the same receive threads).

Per delivery policy, when `capacity` items are waiting:
- latest-wins drops the oldest (counted in `dropped`): a consumer always gets the newest data;
- never-drop never discards silently: the queue records a gap, and the consumer's next read after
  the items before the gap raises `SubscriberOverrun` with the number lost. The transport itself is
  reliable with blocking congestion control, so messages are only lost when a consumer falls more
  than `capacity` messages behind.
"""

from __future__ import annotations

import asyncio
import threading
from collections import deque
from typing import Generic, TypeVar

from services.core.errors import ServiceError

Item = TypeVar("Item")


class SubscriberOverrun(ServiceError):
    """A never-drop subscriber fell more than its capacity behind; `lost` messages were discarded."""

    code = "conflict"

    def __init__(self, lost: int, key: str = "") -> None:
        super().__init__(f"subscriber on {key or 'a never-drop topic'} fell behind: {lost} message(s) lost",
                         details={"lost": lost})
        self.lost = lost


class _Gap:
    __slots__ = ("lost",)

    def __init__(self) -> None:
        self.lost = 0


class SampleQueue(Generic[Item]):
    def __init__(self, loop: asyncio.AbstractEventLoop, capacity: int, drop_oldest: bool, name: str = "") -> None:
        if capacity < 1:
            raise ValueError("queue capacity must be at least 1")
        self.loop, self.capacity, self.drop_oldest, self.name = loop, capacity, drop_oldest, name
        self._items: deque[Item | _Gap] = deque()
        self._lock = threading.Lock()
        self._wake_pending = False
        self._ready = asyncio.Event()
        self.closed = False
        self.received = 0
        self.dropped = 0  # latest-wins: replaced by newer items
        self.lost = 0  # never-drop: overruns

    # --- Zenoh's thread ----------------------------------------------------------------------------
    def push(self, item: Item) -> None:
        with self._lock:
            if self.closed:
                return
            self.received += 1
            if len(self._items) >= self.capacity:
                if self.drop_oldest:
                    self._items.popleft()
                    self.dropped += 1
                else:
                    self._record_gap()
                    return
            self._items.append(item)
            if self._wake_pending:
                return
            self._wake_pending = True
        self._schedule_wake()

    def _record_gap(self) -> None:
        last = self._items[-1] if self._items else None
        gap = last if isinstance(last, _Gap) else _Gap()
        if gap is not last:
            self._items.append(gap)  # one marker past capacity, so the gap keeps its place in order
        gap.lost += 1
        self.lost += 1

    def _schedule_wake(self) -> None:
        try:
            self.loop.call_soon_threadsafe(self._wake)
        except RuntimeError:  # the loop is closed: nobody is waiting any more
            pass

    # --- the event loop ----------------------------------------------------------------------------
    def _wake(self) -> None:
        with self._lock:
            self._wake_pending = False
        self._ready.set()

    def _pop(self) -> Item | None:
        """Next item, None if none is waiting; raises at a gap. Caller holds the lock."""
        item = self._items.popleft()
        if isinstance(item, _Gap):
            raise SubscriberOverrun(item.lost, self.name)
        return item

    def try_get(self) -> Item | None:
        with self._lock:
            return self._pop() if self._items else None

    async def get(self) -> Item | None:
        """The next item; None once the queue is closed and drained."""
        while True:
            with self._lock:
                if self._items:
                    return self._pop()
                if self.closed:
                    return None
                self._ready.clear()  # under the lock: a push after this schedules a fresh wake-up
            await self._ready.wait()

    def close(self) -> None:
        """Thread-safe: consumers drain what is left, then get None."""
        with self._lock:
            self.closed = True
        self._schedule_wake()

    def callback(self, item: Item) -> None:
        """For `zenoh.handlers.Callback(queue.callback, ...)`."""
        self.push(item)
