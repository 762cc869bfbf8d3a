"""Backend registry: a backend is chosen by name from settings; a lab's own plugs in as 'module:Class'."""

from __future__ import annotations

import importlib
from collections.abc import Callable

from services.segmentation.backends.base import BackendContext, SegmentationBackend, TruthSource
from services.segmentation.backends.dense import DenseBackend
from services.segmentation.backends.oracle import OracleBackend

BACKENDS: dict[str, Callable[[BackendContext], SegmentationBackend]] = {
    "dense": DenseBackend,
    "oracle": OracleBackend,
}
NEEDS_TRUTH = frozenset({"oracle"})  # backends the service must hand the rig's truth masks


class UnknownBackend(ValueError):
    pass


def resolve(name: str) -> Callable[[BackendContext], SegmentationBackend]:
    if name in BACKENDS:
        return BACKENDS[name]
    if ":" in name:  # "my_lab.gsam:GroundedSamBackend", importable from the service's environment
        module, _, attribute = name.partition(":")
        factory = getattr(importlib.import_module(module), attribute, None)
        if factory is None:
            raise UnknownBackend(f"{module} has no {attribute!r}")
        return factory
    raise UnknownBackend(f"unknown segmentation backend {name!r}; registered: {sorted(BACKENDS)}, "
                         "or give 'package.module:Class'")


def make_backend(name: str, context: BackendContext) -> SegmentationBackend:
    return resolve(name)(context)


__all__ = ["BACKENDS", "NEEDS_TRUTH", "BackendContext", "SegmentationBackend", "TruthSource", "UnknownBackend",
           "make_backend", "resolve"]
