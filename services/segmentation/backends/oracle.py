"""The `oracle` backend: the rig's exact masks (an upper bound for the benchmark, and for tests).

It reads privileged truth, so it exists for evaluation only — never configure it for real analyses.
"""

from __future__ import annotations

import numpy as np

from services.segmentation.backends.base import BackendContext, SegmentationBackend
from services.segmentation.centroid import Pinhole
from services.segmentation.instances import Instance
from sim_rig.objects.catalogue import PRODUCE


class OracleBackend(SegmentationBackend):
    model_id = "oracle"

    def __init__(self, context: BackendContext) -> None:
        if context.truth is None:
            raise ValueError("the oracle backend needs the rig's truth masks (RIG_TRUTH_MASKS)")
        self.truth = context.truth
        self.min_area_px = context.settings.min_area_px

    @property
    def labels(self) -> list[str]:
        return sorted(PRODUCE)

    def detect(self, rgb: np.ndarray, depth: np.ndarray, labels: list[str],
               camera: Pinhole | None = None) -> list[Instance]:
        instance_map, kinds = self.truth()
        out = []
        for k, kind in enumerate(kinds):
            mask = instance_map == k + 1
            if kind in labels and mask.sum() >= self.min_area_px:
                out.append(Instance(kind, 1.0, mask))
        return out
