"""Segmentation service settings. Env prefix `TACTEX_SEGMENTATION_`."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from schemas.base import KEY_CHUNK
from services.segmentation.centroid import DEFAULT_CENTROID
from services.segmentation.store import DEFAULT_MODEL_ID, MODELS_DIR


class SegmentationSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_SEGMENTATION_", extra="ignore")

    backend: str = Field("dense", description="a registered backend (dense, oracle) or 'package.module:Class'")
    model_dir: Path = Field(MODELS_DIR / DEFAULT_MODEL_ID, description="model folder of the dense backend")
    camera: str = Field("table", pattern=KEY_CHUNK)
    depth_frames: int = Field(10, ge=1, le=60, description="per-pixel median over this many depth frames (TactEx: 10)")
    frame_timeout_s: float = Field(2.0, gt=0, description="how long a request waits for a camera frame")
    min_score: float = Field(0.5, ge=0, le=1, description="detections below this mean class probability are dropped")
    min_area_px: int = Field(30, ge=1, description="smaller blobs are specks, not objects")
    edge_band_px: int = Field(5, ge=1, description="dilation kernel of the Canny edge band whose depth is not trusted")
    centroid_method: Literal["band_filled", "tactex"] = Field(
        DEFAULT_CENTROID, description="band_filled: the band keeps its pixels with inner depth; tactex: it is dropped")
    shape_prior: bool = Field(True, description="dense backend: weigh each blob's colour label by its measured size "
                              "and split touching objects (the model folder's shape_prior.json, if it has one)")
    threads: int = Field(1, ge=1, description="torch threads of the dense backend (1 beats 2 on a busy 2-core CPU)")
