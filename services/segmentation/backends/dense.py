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
from services.segmentation.shape_prior import ShapePrior, fits_none, instance_extents, name_by_size, relabel
from services.segmentation.split import split_minority, split_touching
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
            found = [piece for instance in found
                     for piece in self._by_size(instance, classes, logits, depth, camera, self.shape_prior)]
        return [i for i in found if i.label in labels and i.score >= self.min_score]

    def _by_size(self, instance: Instance, classes: np.ndarray, logits: np.ndarray, depth: np.ndarray,
                 camera: Pinhole, prior: ShapePrior) -> list[Instance]:
        """The blob named by colour and size, or the objects it is cut into: along its distance transform's
        necks when no kind is its size, or along the classes where a region of other classes stands off the
        rest in depth. A cut is kept only where every piece fits a kind."""
        names, background = self.loaded.classes, self.loaded.classes.index(BACKGROUND)

        def sized(mask: np.ndarray) -> tuple[Instance, np.ndarray | None]:
            piece = instance_of(mask, classes, logits, names, background) if mask is not instance.mask else instance
            return piece, instance_extents(mask, depth, camera, self.edge_band_px)

        whole, extents = sized(instance.mask)
        if fits_none(whole, extents, prior):  # touching objects, neither of them the blob's size
            pieces = [sized(piece) for piece in split_touching(instance.mask, self.min_area_px)]
            if len(pieces) > 1 and not any(fits_none(p, e, prior) for p, e in pieces):
                return [relabel(p, e, prior) for p, e in pieces]
        cut = split_minority(instance.mask, classes, names.index(instance.label), depth)
        if len(cut) == 2:  # a small object touching a big one (no neck between them), in other classes
            (rest, rest_extents), region = sized(cut[0]), sized(cut[1])
            named = name_by_size(*region, prior)
            if named is not None and not fits_none(rest, rest_extents, prior):
                return [relabel(rest, rest_extents, prior), named]
        return [relabel(whole, extents, prior)]
