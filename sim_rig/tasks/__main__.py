"""`python -m sim_rig.tasks`: the task rig service `task_rig` (TACTEX_TASK_RIG_TASK=packing|pouring, ...)."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; before anything imports mujoco

from services.core import run  # noqa: E402
from sim_rig.tasks.service import main  # noqa: E402

if __name__ == "__main__":
    run("task_rig", main)
