"""The force watchdog, the README's example of a whole service."""

from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.arm import EStop
from schemas.topics import ARM_ESTOP, WRENCH
from services.core import Node


class SafetySettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SAFETY_", extra="ignore")

    arm: str = "main"
    wrench_sensor: str = "wrist"
    max_force_n: float = 30.0


async def main(node: Node) -> None:
    settings = SafetySettings()
    estop = node.publisher(ARM_ESTOP, arm=settings.arm)
    # A queue of 64, not 1: a watchdog checks every reading of a burst, not only the newest.
    async for wrench in node.subscribe(WRENCH, capacity=64, sensor=settings.wrench_sensor):
        force = sum(f * f for f in wrench.force) ** 0.5
        if force > settings.max_force_n:
            estop.put(EStop(reason=f"wrist force {force:.1f} N > {settings.max_force_n:g} N"))
