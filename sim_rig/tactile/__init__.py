"""GelSight Mini simulation with hardness physics: the gel/object split, shading, markers, noise."""

from sim_rig.tactile.gelsight import GelSightConfig, GelSightSim, Light, TactilePress, default_config, setup_b
from sim_rig.tactile.hardness import gel_share, shore00_to_young_mpa

__all__ = [
    "GelSightConfig",
    "GelSightSim",
    "Light",
    "TactilePress",
    "default_config",
    "gel_share",
    "setup_b",
    "shore00_to_young_mpa",
]
