"""Tactile service settings. Env prefix `TACTEX_TACTILE_`."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class TactileSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_TACTILE_", extra="ignore")

    sensor: str = "gelsight"
    reference_timeout_s: float = Field(2.0, gt=0, description="how long a reference request waits for a frame")
    model_dir: Path | None = Field(None, description="hardness model folder (weights.pt + card.json); "
                                                  "None: the shipped CPU default")
    mc_samples: int = Field(16, ge=1, le=256, description="MC-dropout passes behind the uncertainty")
    mirror_average: bool | None = Field(None, description="read a press as the mean over it and its left-right "
                                        "mirror; None: when the model was trained on flipped presses")
