"""Pouring: beads from a held 150 ml cup into a 250 ml cup on the scale, to 40 g (MULSA §4.2)."""

from sim_rig.tasks.pouring.expert import PouringExpert
from sim_rig.tasks.pouring.task import TEST_START_GRAMS, TRAIN_START_GRAMS, PouringConfig, PouringTask, default_config

__all__ = ["TEST_START_GRAMS", "TRAIN_START_GRAMS", "PouringConfig", "PouringExpert", "PouringTask", "default_config"]
