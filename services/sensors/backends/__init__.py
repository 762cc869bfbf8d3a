"""The backend registry: a (settings, driver) pair per backend and device kind, chosen by name.

    make_driver("camera", "realsense", device="table")  →  a connected-to-nothing RealSenseCamera

Each backend module registers its pairs on import; adding a backend is one module and one import here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from pydantic_settings import BaseSettings

from services.core import BadRequest
from services.sensors.backends.base import BlockingDriver, DeviceLost, DeviceUnavailable, Driver, require

if TYPE_CHECKING:
    from services.core import Node

Kind = Literal["camera", "tactile", "audio", "scale", "wrench"]
KINDS: tuple[Kind, ...] = ("camera", "tactile", "audio", "scale", "wrench")


@dataclass(frozen=True)
class Backend:
    name: str
    kind: Kind
    config: type[BaseSettings]  # read from the environment when the driver is made
    driver: type[Driver]


REGISTRY: dict[tuple[Kind, str], Backend] = {}


def register(kind: Kind, name: str, config: type[BaseSettings]):  # noqa: ANN201 - a class decorator
    def add(driver: type[Driver]) -> type[Driver]:
        driver.kind, driver.backend = kind, name
        REGISTRY[(kind, name)] = Backend(name, kind, config, driver)
        return driver
    return add


def backends_for(kind: Kind) -> list[str]:
    return sorted(name for k, name in REGISTRY if k == kind)


def make_driver(kind: Kind, name: str, device: str, node: Node | None = None,
                config: BaseSettings | None = None) -> Driver:
    """The driver registered for (kind, name), with its settings from the environment unless given."""
    try:
        backend = REGISTRY[(kind, name)]
    except KeyError:
        raise BadRequest(f"no {kind} backend {name!r}; available: {', '.join(backends_for(kind))}, none") from None
    return backend.driver(config if config is not None else backend.config(), device, node)


# Registration happens on import; the vendor SDKs themselves are imported only in `connect()`.
from services.sensors.backends import gelsight, microphone, realsense, scale, sim  # noqa: E402, F401

__all__ = ["KINDS", "REGISTRY", "Backend", "BlockingDriver", "DeviceLost", "DeviceUnavailable", "Driver", "Kind",
           "backends_for", "make_driver", "register", "require"]
