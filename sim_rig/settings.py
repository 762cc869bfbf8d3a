"""Rig settings. Env prefix `TACTEX_RIG_`."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

SCENES_DIR = Path(__file__).parent / "scenes"


class RigSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_RIG_", extra="ignore")

    scene: str = Field("fruit_market", description="a shipped scene name, or a path to a YAML/JSON scene file")
    mode: Literal["realtime", "fast"] = Field("realtime", description="pace to the wall clock, or run flat out")
    control_dt_s: float = Field(0.008, gt=0, description="simulated time per tick; a multiple of the arm's 4 ms")
    camera_hz: float = Field(30.0, gt=0)
    clock_hz: float = Field(10.0, gt=0)
    truth_hz: float = Field(2.0, gt=0)
    scale_hz: float = Field(10.0, gt=0)
    camera: str = "table"
    arm_hz: float = Field(50.0, gt=0, description="arm state and wrench")
    tactile_hz: float = Field(30.0, gt=0)
    arm: str = "main"
    tactile_sensor: str = "gelsight"
    wrench_sensor: str = "wrist"
    mic: str = "gripper"
