"""The default backend: the rig-trained U-Net, per-pixel classes → connected components, each named by its
colour votes and, where the model folder has a shape prior and the frame its intrinsics, by its size too (a
blob no kind is the size of is split where it can be: touching fruit)."""

from __future__ import annotations

import numpy as np
import torch

from services.segmentation.backends.base import BackendContext, SegmentationBackend
from services.segmentation.centroid import Pinhole
from services.segmentation.inference import predict_classes
from services.segmentation.instances import Instance, instance_of, instances
from services.segmentation.labels import BACKGROUND
from services.segmentation.shape_prior import ShapePrior, fits_none, instance_extents, relabel
from services.segmentation.split import split_touching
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
        background = self.loaded.classes.index(BACKGROUND)
        found = instances(classes, logits, self.loaded.classes, self.min_area_px, background=background)
        if self.shape_prior is not None and camera is not None:
            prior = self.shape_prior

            def sized(instance: Instance) -> tuple[Instance, np.ndarray | None]:
                return instance, instance_extents(instance.mask, depth, camera, self.edge_band_px)

            refined = []
            for instance, extents in map(sized, found):
                if fits_none(instance, extents, prior):  # touching objects? keep a cut only where every piece fits
                    pieces = [sized(instance_of(piece, classes, logits, self.loaded.classes, background))
                              for piece in split_touching(instance.mask, self.min_area_px)]
                    if len(pieces) > 1 and not any(fits_none(p, e, prior) for p, e in pieces):
                        refined += [relabel(p, e, prior) for p, e in pieces]
                        continue
                refined.append(relabel(instance, extents, prior))
            found = refined
        return [i for i in found if i.label in labels and i.score >= self.min_score]
