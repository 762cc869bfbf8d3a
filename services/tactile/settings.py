"""Tactile service settings. Env prefix `TACTEX_TACTILE_`."""

from __future__ import annotations

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class TactileSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_TACTILE_", extra="ignore")

    sensor: str = "gelsight"
    reference_timeout_s: float = Field(2.0, gt=0, description="how long a reference request waits for a frame")
