"""The classes the dense segmenter tells apart: background and every produce kind of the rig catalogue."""

from __future__ import annotations

from sim_rig.objects.catalogue import PRODUCE

BACKGROUND = "background"
PRODUCE_CLASSES: tuple[str, ...] = (BACKGROUND, *sorted(PRODUCE))  # index = class id in label maps
