"""Backend registry: each backend is a settings class (its own env prefix) and a driver built from it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from pydantic_settings import BaseSettings

from services.arm.backends.base import ArmDriver
from services.arm.backends.sim import SimConfig, SimDriver
from services.arm.backends.xarm import XArmConfig, XArmDriver
from services.arm.settings import ArmSettings
from services.core import Node


@dataclass(frozen=True)
class Backend:
    config: type[BaseSettings]
    build: Callable[[Node, ArmSettings, BaseSettings], ArmDriver]


BACKENDS: dict[str, Backend] = {
    "sim": Backend(SimConfig, lambda node, settings, config: SimDriver(node, settings, config)),
    "xarm": Backend(XArmConfig, lambda node, settings, config: XArmDriver(settings, config)),
}


def make_driver(node: Node, settings: ArmSettings) -> ArmDriver:
    backend = BACKENDS[settings.backend]
    return backend.build(node, settings, backend.config())


__all__ = ["BACKENDS", "ArmDriver", "Backend", "make_driver"]
