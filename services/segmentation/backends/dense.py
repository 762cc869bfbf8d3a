"""The default backend: the rig-trained U-Net, per-pixel classes → connected components."""

from __future__ import annotations

import numpy as np
import torch

from services.segmentation.backends.base import BackendContext, SegmentationBackend
from services.segmentation.inference import predict_classes
from services.segmentation.instances import Instance, instances
from services.segmentation.labels import BACKGROUND
from services.segmentation.store import load_model


class DenseBackend(SegmentationBackend):
    def __init__(self, context: BackendContext) -> None:
        settings = context.settings
        torch.set_num_threads(settings.threads)
        self.loaded = load_model(settings.model_dir)
        self.model_id = self.loaded.model_id
        self.min_score, self.min_area_px = settings.min_score, settings.min_area_px

    @property
    def labels(self) -> list[str]:
        return [c for c in self.loaded.classes if c != BACKGROUND]

    def detect(self, rgb: np.ndarray, depth: np.ndarray, labels: list[str]) -> list[Instance]:
        classes, logits = predict_classes(self.loaded.network, rgb, depth)
        found = instances(classes, logits, self.loaded.classes, self.min_area_px,
                          background=self.loaded.classes.index(BACKGROUND))
        return [i for i in found if i.label in labels and i.score >= self.min_score]
