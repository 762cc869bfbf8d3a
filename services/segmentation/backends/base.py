"""The interface every segmentation backend implements, and what a backend gets to build itself."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from services.segmentation.centroid import Pinhole
from services.segmentation.instances import Instance
from services.segmentation.settings import SegmentationSettings

# () → (H×W instance map, 0 = background and k + 1 = kinds[k]; kinds): the rig's privileged truth masks
TruthSource = Callable[[], tuple[np.ndarray, list[str]]]


@dataclass(frozen=True)
class BackendContext:
    settings: SegmentationSettings
    truth: TruthSource | None = None  # only the oracle may use it


class SegmentationBackend(ABC):
    """Finds object instances in one aligned RGB-D frame. Built once, at service start; not thread-safe."""

    model_id: str

    @property
    @abstractmethod
    def labels(self) -> list[str]:
        """Every label this backend can find (a request for any other is refused)."""

    @abstractmethod
    def detect(self, rgb: np.ndarray, depth: np.ndarray, labels: list[str],
               camera: Pinhole | None = None) -> list[Instance]:
        """Instances of `labels` (each in `self.labels`) in H×W×3 uint8 RGB with H×W depth in metres;
        `camera`, the frame's intrinsics, for a backend that measures objects in metres."""

    def close(self) -> None:  # noqa: B027 - optional hook, most backends hold nothing to free
        """Free what the backend holds (models, sessions)."""
