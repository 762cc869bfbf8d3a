"""What every driver is: `connect()` (fails fast with a clear `DeviceUnavailable`), an async stream of
canonical messages, `close()`. Drivers that block on an SDK read subclass `BlockingDriver`."""

from __future__ import annotations

import asyncio
import importlib
import logging
import threading
from abc import ABC, abstractmethod
from collections.abc import AsyncIterator
from types import ModuleType
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel

from services.core import ServiceUnavailable
from services.core.bridge import SampleQueue

if TYPE_CHECKING:
    from services.core import Node

log = logging.getLogger(__name__)


class DeviceUnavailable(ServiceUnavailable):
    """A backend's SDK or device is missing; the message names which."""


def require(module: str, package: str, backend: str) -> ModuleType:
    """Import an optional vendor SDK at connect time, or say which package to install."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise DeviceUnavailable(f"the {backend} backend needs the Python package {package!r} "
                                f"(pip install {package}); importing {module!r} failed: {exc}") from exc
    except OSError as exc:  # the wrapper is installed but its native library is not (e.g. PortAudio)
        raise DeviceUnavailable(f"the {backend} backend's package {package!r} cannot load its native library: "
                                f"{exc}") from exc


class Driver(ABC):
    """One device. `device` is the canonical name it publishes under (e.g. camera "table")."""

    kind: str = ""
    backend: str = ""

    def __init__(self, config: Any, device: str, node: Node | None = None) -> None:
        self.config = config
        self.device = device
        self.node = node  # only the sim backend talks to the bus; hardware drivers ignore it

    @abstractmethod
    def connect(self) -> None:
        """Open the device; raise `DeviceUnavailable` naming what is missing."""

    @abstractmethod
    def frames(self) -> AsyncIterator[BaseModel]:
        """Canonical messages, as they arrive."""

    def close(self) -> None:  # noqa: B027 - most drivers hold something to close, some do not
        """Release the device; safe to call twice."""


class DeviceLost(ServiceUnavailable):
    """A connected device stopped answering."""


class BlockingDriver(Driver):
    """A driver whose SDK blocks in `read()`. A daemon reader thread calls it, so a slow device never
    stalls the event loop and a read stuck in the SDK never holds the process at exit. Only one thread
    is ever inside the SDK: while the reader runs, it is also the one that releases the device."""

    capacity = 4  # messages waiting for the loop; the oldest is dropped (sensor streams are latest-wins)

    def __init__(self, config: Any, device: str, node: Node | None = None) -> None:
        super().__init__(config, device, node)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._release_lock = threading.Lock()
        self._released = False

    @abstractmethod
    def read(self) -> BaseModel | None:
        """Block until the next message; None when nothing came within the SDK's timeout."""

    @abstractmethod
    def release(self) -> None:
        """Free the SDK's handles (called once, by `close()` or by the reader thread as it ends)."""

    async def frames(self) -> AsyncIterator[BaseModel]:
        queue: SampleQueue[Any] = SampleQueue(asyncio.get_running_loop(), self.capacity, drop_oldest=True,
                                              name=f"{self.kind}/{self.device}")
        self._thread = threading.Thread(target=self._read_loop, args=(queue,), daemon=True,
                                        name=f"sensors-{self.kind}-{self.device}")
        self._thread.start()
        try:
            while (item := await queue.get()) is not None:
                if isinstance(item, BaseException):
                    raise item
                yield item
        finally:
            self._stop.set()  # the reader releases the device after its current read
            queue.close()

    def close(self) -> None:
        self._stop.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=0.2)  # a read in progress usually returns within the SDK's timeout
            if thread.is_alive():
                return  # still inside the SDK: the reader releases the device when the read returns
        self._release_once()

    def _release_once(self) -> None:
        with self._release_lock:
            if self._released:
                return
            self._released = True
        try:
            self.release()
        except Exception:  # releasing a device that is already gone must not mask why it went
            log.exception("releasing the device failed", extra={"kind": self.kind, "device": self.device})

    def _read_loop(self, queue: SampleQueue[Any]) -> None:
        try:
            while not self._stop.is_set():
                try:
                    message = self.read()
                except Exception as exc:  # hand the failure to the loop, where the service reports it
                    if not self._stop.is_set():
                        queue.push(exc if isinstance(exc, DeviceLost) else DeviceLost(
                            f"{self.backend} {self.kind} {self.device!r}: {type(exc).__name__}: {exc}"))
                        queue.close()
                    return
                if message is not None:
                    queue.push(message)
        finally:
            if self._stop.is_set():
                self._release_once()
