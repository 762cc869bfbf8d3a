"""Orchestrator settings. Env prefix `TACTEX_ORCHESTRATOR_`."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class OrchestratorSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ORCHESTRATOR_", extra="ignore")

    store_path: Path = Field(Path("var/orchestrator/jobs.sqlite3"), description="job store; survives restarts")
    max_queued: int = Field(100, ge=1, description="submissions beyond this are refused (conflict)")
    arm: str = "main"
    tactile_sensor: str = "gelsight"
