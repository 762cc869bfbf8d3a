"""Which service instances are alive, from Zenoh liveliness, including the ones that died."""

from __future__ import annotations

import asyncio
import contextlib
import time
from dataclasses import dataclass, field

from services.core import Node

MAX_LOST = 50  # lost instances kept for display; older ones are forgotten


@dataclass
class Instance:
    service: str
    instance: str
    alive: bool
    since: float = field(default_factory=time.time)


class ServiceMonitor:
    """Follows liveliness tokens; an instance whose token vanished stays listed as not alive."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self.instances: dict[tuple[str, str], Instance] = {}
        self._task: asyncio.Task | None = None

    def start(self) -> None:
        self._task = asyncio.create_task(self._follow(), name="gateway.monitor")

    async def _follow(self) -> None:
        async for alive, service, instance in self.node.watch_alive():
            self.instances[(service, instance)] = Instance(service, instance, alive)
            self._forget_old_losses()

    def _forget_old_losses(self) -> None:
        lost = sorted((i for i in self.instances.values() if not i.alive), key=lambda i: i.since)
        for inst in lost[:-MAX_LOST]:
            del self.instances[(inst.service, inst.instance)]

    def alive(self, service: str) -> list[Instance]:
        return [i for i in self.instances.values() if i.service == service and i.alive]

    def missing(self, expected: list[str]) -> list[str]:
        """Expected services, and services seen before, that have no live instance now.

        A crashed instance that was restarted leaves its old entry as not alive, but the service is
        not missing: its new instance is up.
        """
        known = set(expected) | {i.service for i in self.instances.values()}
        return sorted(s for s in known if not self.alive(s))

    def snapshot(self) -> list[Instance]:
        return sorted(self.instances.values(), key=lambda i: (i.service, i.instance))

    async def stop(self) -> None:
        if self._task:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
