"""Gateway settings. Env prefix `TACTEX_GATEWAY_`."""

from __future__ import annotations

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from services.core.settings import EnvList


class GatewaySettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_GATEWAY_", extra="ignore")

    host: str = "127.0.0.1"
    port: int = Field(8000, ge=1, le=65535)
    expected_services: EnvList = Field(
        default_factory=lambda: ["orchestrator"],
        description="services /health reports as missing when none of their instances is alive",
    )
    health_timeout_s: float = Field(1.0, gt=0, description="how long /health waits for each instance's answer")
    stream_max_hz: float = Field(30.0, gt=0, description="upper bound on a client's requested stream rate")
    jpeg_quality: int = Field(80, ge=10, le=100)
