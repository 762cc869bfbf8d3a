"""The default backend: the rig-trained U-Net, per-pixel classes → connected components, each named by its
colour votes and, where the model folder has a shape prior and the frame its intrinsics, by its size too."""

from __future__ import annotations

import numpy as np
import torch

from services.segmentation.backends.base import BackendContext, SegmentationBackend
from services.segmentation.centroid import Pinhole
from services.segmentation.inference import predict_classes
from services.segmentation.instances import Instance, instances
from services.segmentation.labels import BACKGROUND
from services.segmentation.shape_prior import ShapePrior, instance_extents, relabel
from services.segmentation.store import load_model


class DenseBackend(SegmentationBackend):
    def __init__(self, context: BackendContext) -> None:
        settings = context.settings
        torch.set_num_threads(settings.threads)
        self.loaded = load_model(settings.model_dir)
        self.model_id = self.loaded.model_id
        self.min_score, self.min_area_px = settings.min_score, settings.min_area_px
        self.edge_band_px = settings.edge_band_px
        self.shape_prior = ShapePrior.load(settings.model_dir) if settings.shape_prior else None

    @property
    def labels(self) -> list[str]:
        return [c for c in self.loaded.classes if c != BACKGROUND]

    def detect(self, rgb: np.ndarray, depth: np.ndarray, labels: list[str],
               camera: Pinhole | None = None) -> list[Instance]:
        classes, logits = predict_classes(self.loaded.network, rgb, depth)
        found = instances(classes, logits, self.loaded.classes, self.min_area_px,
                          background=self.loaded.classes.index(BACKGROUND))
        if self.shape_prior is not None and camera is not None:
            prior = self.shape_prior
            found = [relabel(i, instance_extents(i.mask, depth, camera, self.edge_band_px), prior) for i in found]
        return [i for i in found if i.label in labels and i.score >= self.min_score]
