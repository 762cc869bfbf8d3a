"""`python -m sim_rig`: the rig service (TACTEX_RIG_SCENE, TACTEX_RIG_MODE, ...)."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; before anything imports mujoco

from services.core import run  # noqa: E402
from sim_rig.service import main  # noqa: E402

if __name__ == "__main__":
    run("rig", main)
