"""Sensor messages: what cameras, GelSights, microphones, scales and wrench sensors publish."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from schemas.base import Message, NDArray, Stamp, Transform


class CameraIntrinsics(Message):
    """Pinhole model with Brown–Conrady distortion, pixels."""

    width: int = Field(gt=0)
    height: int = Field(gt=0)
    fx: float = Field(gt=0)
    fy: float = Field(gt=0)
    cx: float
    cy: float
    distortion: list[float] = Field(default_factory=lambda: [0.0] * 5, description="k1 k2 p1 p2 k3")


class RgbdFrame(Message):
    """Colour and depth from one camera, depth aligned to colour."""

    stamp: Stamp
    camera: str
    rgb: NDArray("uint8", 3) = Field(description="H×W×3, RGB order")
    depth: NDArray("float32", 2) = Field(description="H×W metres; 0 where invalid")
    intrinsics: CameraIntrinsics
    extrinsics: Transform | None = Field(None, description="base_T_camera, once calibrated")

    @model_validator(mode="after")
    def _shapes_agree(self) -> RgbdFrame:
        h, w = self.rgb.shape[:2]
        if self.rgb.shape[2] != 3:
            raise ValueError(f"rgb must be H×W×3, got {self.rgb.shape}")
        if self.depth.shape != (h, w):
            raise ValueError(f"depth {self.depth.shape} does not match rgb {(h, w)}")
        if (self.intrinsics.width, self.intrinsics.height) != (w, h):
            raise ValueError("intrinsics size does not match the image")
        return self


class TactileFrame(Message):
    """One GelSight image, optionally with the marker centroids found in it."""

    stamp: Stamp
    sensor: str
    image: NDArray("uint8", 3) = Field(description="H×W×3, RGB order")
    markers: NDArray("float32", 2) | None = Field(None, description="N×2 marker centroids (x, y) in pixels")

    @model_validator(mode="after")
    def _check(self) -> TactileFrame:
        if self.image.shape[2] != 3:
            raise ValueError(f"image must be H×W×3, got {self.image.shape}")
        if self.markers is not None and self.markers.shape[1:] != (2,):
            raise ValueError(f"markers must be N×2, got {self.markers.shape}")
        return self


class AudioChunk(Message):
    """A block of interleaved PCM samples; `stamp.t` is the time of the first sample."""

    stamp: Stamp
    mic: str
    sample_rate: int = Field(gt=0, description="Hz")
    channels: int = Field(1, gt=0)
    pcm: NDArray(None, 2) = Field(description="frames×channels, int16 or float32 in [-1, 1]")

    @model_validator(mode="after")
    def _check(self) -> AudioChunk:
        if self.pcm.dtype not in (np.int16, np.float32):
            raise ValueError(f"pcm must be int16 or float32, got {self.pcm.dtype}")
        if self.pcm.shape[1] != self.channels:
            raise ValueError(f"pcm has {self.pcm.shape[1]} channels, header says {self.channels}")
        return self

    @property
    def duration_s(self) -> float:
        return self.pcm.shape[0] / self.sample_rate


class ScaleReading(Message):
    stamp: Stamp
    scale: str
    grams: float
    stable: bool = True


class Wrench(Message):
    """Force (N) and torque (N·m) in `stamp.frame_id`; optional joint torques (N·m)."""

    stamp: Stamp
    sensor: str
    force: tuple[float, float, float]
    torque: tuple[float, float, float]
    joint_torques: list[float] | None = None


class DepthFilterRequest(Message):
    """Ask the sensors service for a per-pixel median over the last N depth frames (TactEx uses 10)."""

    camera: str = "table"
    frames: int = Field(10, ge=1, le=60)
    fresh: bool = Field(True, description="only frames captured after the request arrived, so a scene that "
                        "just changed (objects placed, arm moved away) is not mixed with the old one")


SensorKind = Literal["camera", "tactile", "audio", "scale", "wrench"]


class AudioWindowRequest(Message):
    """The last `seconds` of a microphone, resampled (MULSA uses 3 s at 16 kHz)."""

    mic: str = "gripper"
    seconds: float = Field(3.0, gt=0, le=30)
    sample_rate: int = Field(16000, gt=0)


class ExtrinsicsUpdate(Message):
    """A new base_T_camera from calibration; the sensors service stores it and publishes it with frames."""

    camera: str = "table"
    transform: Transform
