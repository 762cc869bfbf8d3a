"""Settings every service shares: which robot, how to reach Zenoh, how to log. Env prefix `TACTEX_`."""

from __future__ import annotations

import json
import uuid
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from schemas.base import KEY_CHUNK

DEFAULT_ROUTER = "tcp/127.0.0.1:7447"


def _split_list(value: object) -> object:
    """Environment lists: `a,b,c` or a JSON list."""
    if isinstance(value, str):
        text = value.strip()
        return json.loads(text) if text.startswith("[") else [v.strip() for v in text.split(",") if v.strip()]
    return value


EnvList = Annotated[list[str], NoDecode, BeforeValidator(_split_list)]


class CoreSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_", extra="ignore")

    robot_id: str = Field("rig0", pattern=KEY_CHUNK, description="namespaces every key")
    zenoh_mode: Literal["client", "peer", "router"] = "client"
    zenoh_connect: EnvList = Field(default_factory=lambda: [DEFAULT_ROUTER])
    zenoh_listen: EnvList = Field(default_factory=list)
    connect_timeout_s: float = Field(10.0, gt=0, description="how long to retry reaching the router at start")
    instance: str = Field(default_factory=lambda: uuid.uuid4().hex[:8], pattern=KEY_CHUNK)
    log_level: str = "INFO"
    log_format: Literal["json", "text"] = "json"

    def zenoh_config_json(self) -> str:
        """Explicit endpoints, multicast scouting off (DESIGN §3)."""
        config: dict[str, object] = {
            "mode": self.zenoh_mode,
            "connect": {"endpoints": self.zenoh_connect},
            "listen": {"endpoints": self.zenoh_listen},
            "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": self.zenoh_mode != "client"}},
        }
        return json.dumps(config)
