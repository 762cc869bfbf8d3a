"""Sensors service settings. Env prefix `TACTEX_SENSORS_`; each backend has its own settings class
beside its driver (`TACTEX_SENSORS_<BACKEND>_...`)."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import KEY_CHUNK
from services.core.settings import EnvList


class SensorsSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SENSORS_", extra="ignore")

    # one backend per device kind; "none" leaves that device out
    camera_backend: str = "sim"
    tactile_backend: str = "sim"
    audio_backend: str = "sim"
    scale_backend: str = "sim"
    wrench_backend: str = "sim"

    camera: str = Field("table", pattern=KEY_CHUNK)
    # more cameras on the same backend, streamed only (no depth history, extrinsics or queries): e.g. the
    # wrist view a MULSA policy reads beside the table camera
    extra_cameras: EnvList = Field(default_factory=list, description="comma-separated camera names")
    tactile: str = Field("gelsight", pattern=KEY_CHUNK)
    mic: str = Field("gripper", pattern=KEY_CHUNK)
    scale: str = Field("table", pattern=KEY_CHUNK)
    wrench: str = Field("wrist", pattern=KEY_CHUNK)

    calibration_dir: Path = Path("var/calibration")
    depth_history: int = Field(60, ge=1, le=600, description="depth frames kept for the median (requests ask ≤ 60)")
    audio_buffer_s: float = Field(30.0, gt=0, description="ring buffer length; windows ask ≤ 30 s")
    wait_for_data_s: float = Field(3.0, ge=0, description="how long a query waits for missing frames or samples")
    stale_after_s: float = Field(2.0, gt=0, description="a device silent this long makes health degraded")
