"""Touching objects: connected components make one blob of two fruit that touch. A blob whose size fits no
kind (`shape_prior.fits_none`) is cut along the necks of its distance transform, the classic watershed
split of touching round objects; the dense backend keeps the cut only if every piece fits a kind.

A small fruit touching a big one can leave the blob the big one's size (a lying strawberry beside an
orange): then the cut follows the classes, where the blob's pixels of other classes form one region
that stands off the rest in depth (`split_minority`)."""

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


MIN_MINORITY_PX = 150  # a region of other classes smaller than this is a fruit's misread patch, not an object
MIN_DEPTH_STEP_M = 0.015  # across the seam of two objects depth jumps (a strawberry by an orange: ~60 mm); on
# one fruit's surface it runs on (median-filtered depth noise ~1 mm, a steep rim a few mm a pixel)


def split_minority(mask: np.ndarray, classes: np.ndarray, majority: int, depth: np.ndarray) -> list[np.ndarray]:
    """`[rest, region]` when the blob's largest connected region of classes other than `majority` has at
    least `MIN_MINORITY_PX` and, along its seam with the rest, a median depth step of `MIN_DEPTH_STEP_M`;
    `[mask]` otherwise."""
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    if not rows.size:
        return [mask]
    box = np.s_[max(rows[0] - 1, 0):rows[-1] + 2, max(cols[0] - 1, 0):cols[-1] + 2]  # the blob, 1 px round it
    blob, blob_classes, blob_depth = mask[box], classes[box], depth[box]
    other = (blob & (blob_classes != majority)).astype(np.uint8)
    count, regions, stats, _ = cv2.connectedComponentsWithStats(other, connectivity=8)
    if count < 2:
        return [mask]
    largest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    region = regions == largest
    rest = blob & ~region
    if stats[largest, cv2.CC_STAT_AREA] < MIN_MINORITY_PX or not rest.any():
        return [mask]
    kernel = np.ones((3, 3), np.uint8)
    region_seam = blob_depth[region & cv2.dilate(rest.astype(np.uint8), kernel).astype(bool)]
    rest_seam = blob_depth[rest & cv2.dilate(region.astype(np.uint8), kernel).astype(bool)]
    region_seam, rest_seam = region_seam[region_seam > 0], rest_seam[rest_seam > 0]  # 0: no depth reading
    if not (region_seam.size and rest_seam.size):
        return [mask]
    if abs(float(np.median(region_seam)) - float(np.median(rest_seam))) < MIN_DEPTH_STEP_M:
        return [mask]
    pieces = [np.zeros_like(mask), np.zeros_like(mask)]
    pieces[0][box], pieces[1][box] = rest, region
    return pieces
