"""The force watchdog, the README's example of a whole service."""

import time

from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.arm import EStop
from schemas.topics import ARM_ESTOP, WRENCH
from services.core import Node


class SafetySettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SAFETY_", extra="ignore")

    arm: str = "main"
    wrench_sensor: str = "wrist"
    max_force_n: float = 30.0
    stale_after_s: float = 0.5  # no wrench for this long: the watchdog is blind, and says so


async def main(node: Node) -> None:
    settings = SafetySettings()
    estop = node.publisher(ARM_ESTOP, arm=settings.arm)
    last_seen, engaged = 0.0, False
    node.set_health_check(lambda: ("ok", {}) if time.monotonic() - last_seen < settings.stale_after_s
                          else ("degraded", {"reason": "no wrench readings"}))
    # A queue of 64, not 1: a watchdog checks every reading of a burst, not only the newest.
    async for wrench in node.subscribe(WRENCH, capacity=64, sensor=settings.wrench_sensor):
        last_seen = time.monotonic()
        force = sum(f * f for f in wrench.force) ** 0.5
        if force > settings.max_force_n and not engaged:  # one e-stop per excursion, not per reading
            estop.put(EStop(reason=f"wrist force {force:.1f} N > {settings.max_force_n:g} N"))
        engaged = force > settings.max_force_n
