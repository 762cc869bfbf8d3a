"""Backend registry: registered names, 'module:Class' plug-ins, typed refusal, the oracle's filtering."""

from __future__ import annotations

import numpy as np
import pytest

from services.segmentation.backends import BACKENDS, BackendContext, SegmentationBackend, UnknownBackend, make_backend
from services.segmentation.centroid import Pinhole
from services.segmentation.instances import Instance
from services.segmentation.settings import SegmentationSettings


class OneBoxBackend(SegmentationBackend):
    """What a lab's plug-in looks like: finds one 'lime' box in the frame centre."""

    model_id = "one-box"

    def __init__(self, context: BackendContext) -> None:
        self.settings = context.settings

    @property
    def labels(self) -> list[str]:
        return ["lime"]

    def detect(self, rgb: np.ndarray, depth: np.ndarray, labels: list[str],
               camera: Pinhole | None = None) -> list[Instance]:
        mask = np.zeros(depth.shape, bool)
        mask[10:20, 10:20] = True
        return [Instance("lime", 0.7, mask)] if "lime" in labels else []


def test_registry_names_the_shipped_backends_and_refuses_unknown_ones() -> None:
    assert {"dense", "oracle"} <= set(BACKENDS)
    with pytest.raises(UnknownBackend, match="registered: .*dense.*oracle"):
        make_backend("yolo", BackendContext(SegmentationSettings()))


def test_a_plug_in_loads_by_module_and_class_name() -> None:
    backend = make_backend(f"{__name__}:OneBoxBackend", BackendContext(SegmentationSettings()))
    assert backend.model_id == "one-box"
    found = backend.detect(np.zeros((30, 30, 3), np.uint8), np.zeros((30, 30), np.float32), ["lime"])
    assert len(found) == 1 and found[0].mask.sum() == 100
    with pytest.raises(UnknownBackend, match="has no 'Nope'"):
        make_backend(f"{__name__}:Nope", BackendContext(SegmentationSettings()))


def test_oracle_returns_truth_masks_of_the_requested_kinds_only() -> None:
    instance_map = np.zeros((40, 40), np.int16)
    instance_map[2:12, 2:12] = 1
    instance_map[20:35, 20:35] = 2
    instance_map[38, 38] = 3  # one visible pixel: below min_area_px
    context = BackendContext(SegmentationSettings(min_area_px=5),
                             truth=lambda: (instance_map, ["lime", "kiwi", "apple"]))
    oracle = make_backend("oracle", context)
    found = oracle.detect(np.zeros((40, 40, 3), np.uint8), np.zeros((40, 40), np.float32), ["kiwi", "apple"])
    assert [(i.label, int(i.mask.sum())) for i in found] == [("kiwi", 225)]
    with pytest.raises(ValueError, match="truth masks"):
        make_backend("oracle", BackendContext(SegmentationSettings()))
