"""One command at a time: a bounded queue, cancellation by Stop, and the e-stop latch."""

from __future__ import annotations

import asyncio
from collections import deque
from collections.abc import Awaitable, Callable

from schemas.arm import ArmCommand, ArmResult, EStop, Stop
from services.core import Cancelled, Conflict, RequestTimeout
from services.core.waiting import within

Runner = Callable[[ArmCommand], Awaitable[ArmResult]]


class Executor:
    def __init__(self, run: Runner, halt: Callable[[bool], Awaitable[None]], release: Callable[[], Awaitable[None]],
                 queue_size: int) -> None:
        self._run, self._halt, self._release = run, halt, release
        self.queue_size = queue_size
        self._queue: deque[tuple[ArmCommand, asyncio.Future]] = deque()
        self._current: asyncio.Task | None = None
        self._running: asyncio.Future | None = None  # the caller's future of the running command
        self._cancel_reason = ""
        self._wake = asyncio.Event()
        self.estop: EStop | None = None

    @property
    def busy(self) -> bool:
        return self._current is not None

    async def submit(self, command: ArmCommand, timeout_s: float) -> ArmResult:
        """Queue a motion and wait for its result; a Stop is answered at once. A command that overruns
        `timeout_s` (queueing included) is cancelled and the arm halted: nothing moves unattended."""
        if isinstance(command, Stop):
            await self._abort("cancelled by a Stop command", emergency=False)
            return ArmResult(kind="stop")
        if self.estop is not None:
            raise Conflict(f"e-stop engaged ({self.estop.reason or 'no reason given'}): release it before moving",
                           details={"reason": "estop"})
        if self.busy and len(self._queue) >= self.queue_size:
            raise Conflict(f"arm busy: {len(self._queue)} commands already queued (queue size {self.queue_size})",
                           details={"reason": "queue_full"})
        future: asyncio.Future = asyncio.get_running_loop().create_future()
        self._queue.append((command, future))
        self._wake.set()
        try:
            return await within(asyncio.shield(future), timeout_s)
        except TimeoutError:
            if self._running is future:
                await self._abort("timed out", emergency=False, queued_too=False)
            future.cancel()  # still queued: the worker skips it
            raise RequestTimeout(f"{command.kind} did not finish within {timeout_s:g} s") from None

    async def _abort(self, reason: str, emergency: bool, queued_too: bool = True) -> None:
        """Send the halt and cancel in the same loop step, so the running primitive cannot start another
        move between the two (a move the halt cut short would otherwise return and let it go on)."""
        halting = asyncio.ensure_future(self._halt(emergency))
        while queued_too and self._queue:
            _, future = self._queue.popleft()
            if not future.done():
                future.set_exception(Cancelled(f"{reason} while queued"))
        if self._current is not None:
            self._cancel_reason = reason
            self._current.cancel()
        await halting

    async def engage(self, estop: EStop) -> None:
        """Halt now, drop everything, and refuse motion until released."""
        self.estop = estop
        await self._abort(f"e-stop: {estop.reason or 'engaged'}", emergency=True)

    async def disengage(self) -> None:
        await self._release()
        self.estop = None

    async def serve(self) -> None:
        while True:
            while not self._queue:
                self._wake.clear()
                await self._wake.wait()
            command, future = self._queue.popleft()
            if future.done():  # its caller gave up
                continue
            self._current = task = asyncio.ensure_future(self._run(command))
            self._running = future
            await asyncio.wait({task})
            self._current = self._running = None
            if future.done():
                continue
            if task.cancelled():
                future.set_exception(Cancelled(f"{command.kind}: {self._cancel_reason}"))
            elif (exc := task.exception()) is not None:
                future.set_exception(exc)
            else:
                future.set_result(task.result())
