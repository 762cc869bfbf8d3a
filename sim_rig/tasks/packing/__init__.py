"""Dense packing: a held cylinder peg into a base with one of four hidden bumps (MULSA §4.1)."""

from sim_rig.tasks.packing.bases import BASE_KINDS, BaseGeometry
from sim_rig.tasks.packing.expert import PackingExpert
from sim_rig.tasks.packing.task import PackingConfig, PackingTask, default_config

__all__ = ["BASE_KINDS", "BaseGeometry", "PackingConfig", "PackingExpert", "PackingTask", "default_config"]
