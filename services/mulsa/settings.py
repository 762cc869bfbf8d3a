"""MULSA policy service settings. Env prefix `TACTEX_MULSA_`."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import KEY_CHUNK

MODELS_DIR = Path(__file__).parent / "models"
DEFAULT_MODEL = MODELS_DIR / "mulsa-packing-cpu"


class MulsaSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_MULSA_", extra="ignore")

    model_dir: Path = Field(DEFAULT_MODEL, description="a policy checkpoint folder (policy.pt + card.json)")
    ensemble_dirs: list[Path] = Field([], description="more checkpoint folders deciding with model_dir: the mean of "
                                                      "their class probabilities (services/mulsa/policy/ensemble.py); "
                                                      "as env a JSON list")
    arm: str = Field("main", pattern=KEY_CHUNK)
    camera: str = Field("table", pattern=KEY_CHUNK)
    wrist_camera: str = Field("wrist", pattern=KEY_CHUNK, description="read only by models that use the wrist view")
    tactile: str = Field("gelsight", pattern=KEY_CHUNK)
    mic: str = Field("base", pattern=KEY_CHUNK, description="the microphone the model listens to (its card's "
                                                           "`mic` index: 0 gripper, 1 base/cup)")
    wrench: str = Field("wrist", pattern=KEY_CHUNK, description="the sensor whose joint torques the FT models read")
    control_hz: float = Field(10.0, gt=0, description="ticks per second of sensor time (the demonstrations' rate)")
    observation_timeout_s: float = Field(20.0, gt=0, description="wall seconds a tick waits for its observation")
    arm_timeout_s: float = Field(20.0, gt=0, description="wall seconds one delta step may take")
    threads: int = Field(1, ge=1, description="torch threads for inference")
    prior_correction: float = Field(0.0, ge=0.0, le=2.0,
                                    description="weight of the training prior added to the logits (1: undo the "
                                                "class-balanced sampling; 0: the original recipe), "
                                                "services/mulsa/policy/prior.py")
