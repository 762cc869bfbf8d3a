"""Task rig settings. Env prefix `TACTEX_TASK_RIG_`."""

from __future__ import annotations

from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from sim_rig.settings import RigSettings

_TACTEX_RIG = RigSettings.model_fields  # the device names the TactEx rig answers to, so drivers need no change


class TaskRigSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_TASK_RIG_", extra="ignore")

    task: Literal["packing", "pouring"] = "packing"
    variant: str | None = Field(None, description="episode built at start-up; None: the task's first variant")
    seed: int = 0
    arm: str = _TACTEX_RIG["arm"].default
    camera: str = Field("table", description="the fixed table camera")
    wrist_camera: str = "wrist"
    tactile_sensor: str = _TACTEX_RIG["tactile_sensor"].default
    gripper_mic: str = Field("gripper", description="mic 0: on the gripper (the held peg / cup)")
    base_mic: str = Field("base", description="mic 1: the base (packing) or the fixed cup (pouring)")
    scale: str = "table"
    wrench_sensor: str = _TACTEX_RIG["wrench_sensor"].default
    idle_republish_hz: float = Field(20.0, gt=0, description="wall rate of the last arm state while no move comes")
    max_step_m: float = Field(0.005, gt=0, description="a move target further than this from both the commanded "
                                                       "and the measured TCP is refused")
    max_step_deg: float = Field(3.0, gt=0, description="the same for the rotation")
    arm_stiffness: float = Field(1.0, gt=0, le=1.0, description="scale on the arm's servo stiffness "
                                 "(SensorConfig.arm_stiffness): run a policy on the rig its demonstrations had")
