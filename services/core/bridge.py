"""The asyncio bridge: hands Zenoh samples (delivered on Zenoh's threads) to an event loop.

Two queue kinds, one per delivery policy:

- `LatestQueue` (latest-wins): the Zenoh callback only calls `loop.call_soon_threadsafe`; when the
  bounded queue is full the oldest item is dropped and counted. A publisher is never slowed.
- `BackpressureQueue` (never-drop): Zenoh pushes into a bounded `FifoChannel`; one reader thread
  moves items into a bounded asyncio queue and waits while that is full. When the consumer falls
  behind, the channel fills and Zenoh's reliable, blocking congestion control slows the publisher
  instead of losing data. No Python code ever blocks inside a Zenoh callback.
"""

from __future__ import annotations

import asyncio
import logging
import threading
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import zenoh

log = logging.getLogger(__name__)

Item = TypeVar("Item")


class _LoopQueue(Generic[Item]):
    def __init__(self, loop: asyncio.AbstractEventLoop, capacity: int) -> None:
        if capacity < 1:
            raise ValueError("queue capacity must be at least 1")
        self.loop = loop
        self.capacity = capacity
        self.queue: asyncio.Queue[Item | None] = asyncio.Queue(maxsize=capacity)
        self.closed = False
        self.dropped = 0
        self.received = 0

    async def get(self) -> Item | None:
        """The next item, or None once the queue is closed and drained."""
        if self.closed and self.queue.empty():
            return None
        return await self.queue.get()

    def _close_in_loop(self) -> None:
        if self.closed:
            return
        self.closed = True
        # Wake a waiting consumer; drop one item if needed so the sentinel fits.
        if self.queue.full():
            self.queue.get_nowait()
        self.queue.put_nowait(None)

    def close(self) -> None:
        """Thread-safe: end iteration for consumers."""
        try:
            self.loop.call_soon_threadsafe(self._close_in_loop)
        except RuntimeError:  # loop already closed: nobody is waiting any more
            self.closed = True


class LatestQueue(_LoopQueue[Item]):
    def _push(self, item: Item) -> None:
        if self.closed:
            return
        self.received += 1
        if self.queue.full():
            self.queue.get_nowait()
            self.dropped += 1
        self.queue.put_nowait(item)

    def handler(self, convert: Callable[[zenoh.Sample], Item]) -> zenoh.handlers.Callback:
        def on_sample(sample: zenoh.Sample) -> None:
            try:
                self.loop.call_soon_threadsafe(self._push, convert(sample))
            except RuntimeError:  # the loop is gone; the subscriber is being torn down
                pass

        # indirect=False: run on Zenoh's own thread. The callback only hands over to the loop, and the
        # default (a Python thread hop per sample) costs ~150 µs per message.
        return zenoh.handlers.Callback(on_sample, self.close, indirect=False)


class BackpressureQueue(_LoopQueue[Item]):
    def __init__(self, loop: asyncio.AbstractEventLoop, capacity: int) -> None:
        super().__init__(loop, capacity)
        self._thread: threading.Thread | None = None

    def attach(self, channel: Any, convert: Callable[[zenoh.Sample], Item], name: str) -> None:
        """Start the reader thread over a Zenoh `FifoChannel` handler."""

        def pump() -> None:
            try:
                for sample in channel:
                    item = convert(sample)
                    self.received += 1
                    future = asyncio.run_coroutine_threadsafe(self.queue.put(item), self.loop)
                    future.result()  # blocks this reader thread (not Zenoh's) while the queue is full
            except (RuntimeError, asyncio.CancelledError, zenoh.ZError):
                pass  # loop closed or channel torn down
            finally:
                self.close()

        # daemon: a reader never keeps a process alive after its session is gone
        self._thread = threading.Thread(target=pump, name=f"zenoh-reader:{name}", daemon=True)
        self._thread.start()
