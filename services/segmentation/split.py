"""Touching objects: connected components make one blob of two fruit that touch. A blob whose size fits no
kind (`shape_prior.fits_none`) is cut along the necks of its distance transform, the classic watershed
split of touching round objects; the dense backend keeps the cut only if every piece fits a kind."""

from __future__ import annotations

import cv2
import numpy as np
from skimage.segmentation import watershed

CORE_FRACTION = 0.5  # a piece's core: where the distance to the blob's edge is at least this share of its maximum


def split_touching(mask: np.ndarray, min_area_px: int = 30) -> list[np.ndarray]:
    """The blob's pieces, one per core (pieces under `min_area_px` dropped); `[mask]` when it has one core."""
    distance = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    cores = (distance >= CORE_FRACTION * distance.max()).astype(np.uint8) * mask.astype(np.uint8)
    count, markers = cv2.connectedComponents(cores, connectivity=8)
    if count <= 2:  # the background and one core
        return [mask]
    pieces = watershed(-distance, markers, mask=mask)
    return [piece for piece in (pieces == k for k in range(1, count)) if piece.sum() >= min_area_px]
