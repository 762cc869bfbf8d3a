"""The probe's view of touch: canonical TACTILE_FRAME, CONTACT_STATE and TACTILE_REFERENCE only."""

from __future__ import annotations

from typing import TypeVar

from schemas.perception import ContactState, ReferenceSet, SetReference
from schemas.sensors import TactileFrame
from schemas.topics import CONTACT_STATE, TACTILE_FRAME, TACTILE_REFERENCE
from services.core import Node, RequestTimeout, Subscriber
from services.core.waiting import within

T = TypeVar("T", TactileFrame, ContactState)


class TactileClient:
    def __init__(self, node: Node, timeout_s: float) -> None:
        self.node, self.timeout_s = node, timeout_s
        self._frames: dict[str, Subscriber[TactileFrame]] = {}
        self._contacts: dict[str, Subscriber[ContactState]] = {}

    def watch(self, sensor: str) -> None:
        """Subscribe ahead of time, so the first probe does not wait for the subscriptions to match."""
        if sensor not in self._frames:
            self._frames[sensor] = self.node.subscribe(TACTILE_FRAME, sensor=sensor)
            self._contacts[sensor] = self.node.subscribe(CONTACT_STATE, sensor=sensor)

    async def set_reference(self, sensor: str, after_t: float | None = None) -> ReferenceSet:
        """The tactile service's reference: its first frame stamped at or after `after_t` (None: its next)."""
        self.watch(sensor)
        return await self.node.call(TACTILE_REFERENCE, SetReference(sensor=sensor, after_t=after_t), sensor=sensor)

    async def frame_after(self, sensor: str, t: float) -> TactileFrame:
        """The first frame taken at or after robot time `t` (after a move has settled)."""
        self.watch(sensor)
        return await self._after(self._frames[sensor], t, f"tactile frame from {sensor}")

    async def contact_after(self, sensor: str, t: float) -> ContactState:
        self.watch(sensor)
        return await self._after(self._contacts[sensor], t, f"contact state of {sensor} (is services.tactile up?)")

    async def _after(self, sub: Subscriber[T], t: float, what: str) -> T:
        async def first() -> T:
            while True:
                message = sub.try_recv() or await sub.recv()
                if message is None:
                    raise RequestTimeout(f"{what}: subscription closed")
                if message.stamp.t >= t:
                    return message

        try:
            return await within(first(), self.timeout_s)
        except TimeoutError:
            raise RequestTimeout(f"no {what} within {self.timeout_s:g} s") from None
