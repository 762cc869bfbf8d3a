"""Rig settings. Env prefix `TACTEX_RIG_`."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from services.arm.backends.sim import SimConfig

SCENES_DIR = Path(__file__).parent / "scenes"
FAST_CAMERA_HZ_MOVING, FAST_TACTILE_HZ_MOVING = 1.0, 1.0  # fast mode's defaults while the arm moves
REALTIME_CAMERA_HZ, FAST_CAMERA_HZ = 30.0, 10.0  # the camera's default rate with the arm at rest, per mode
REALTIME_TACTILE_HZ, FAST_TACTILE_HZ = 30.0, 10.0  # the gel's default rate with the arm at rest, per mode
FAST_CAMERA_REST_AFTER_S = 0.3  # fast mode: the camera's rest rate starts once the arm has rested this long


class RigSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_RIG_", extra="ignore")

    scene: str = Field("fruit_market", description="a shipped scene name, or a path to a YAML/JSON scene file")
    mode: Literal["realtime", "fast"] = Field("realtime", description="pace to the wall clock, or run flat out")
    control_dt_s: float = Field(0.008, gt=0, description="simulated time per tick; a multiple of the arm's 4 ms")
    # Fast mode runs the clock 2-10× ahead of the wall, so a 30 Hz camera there is 60-300 frames a wall
    # second, each rendered (~10-25 ms on software GL), copied and decoded again by the sensors and
    # segmentation services, on the 2 cores the probe's physics needs. TactEx reads the camera once per job
    # (10 depth frames), so fast mode defaults to 10 Hz: scenarios Sc1-Sc4, 2 scenes each, 3.54 → 3.08 s
    # per object of wall time, the centroid stage unchanged (docs/results/scenarios.md has the full run).
    camera_hz: float | None = Field(None, gt=0, description="camera rate with the arm at rest; unset: 30 in "
                                    "realtime mode, 10 in fast mode")
    clock_hz: float = Field(10.0, gt=0)
    truth_hz: float = Field(2.0, gt=0)
    scale_hz: float = Field(10.0, gt=0)
    camera: str = "table"
    arm_hz: float = Field(50.0, gt=0, description="arm state and wrench")
    # At rest in fast mode nothing waits on the gel's stream: the probe takes the frame sent on the settling
    # sample (below), so a 30 Hz stream was 30 renders, encodes and contact states per simulated second for
    # no reader. At 10 Hz: scenarios Sc1-Sc4, 2 scenes each, 2.62 → 2.53 s per object of wall time.
    tactile_hz: float | None = Field(None, gt=0, description="tactile rate with the arm at rest; unset: 30 in "
                                     "realtime mode, 10 in fast mode")
    audio_hz: float = Field(25.0, gt=0, description="mic blocks per second (40 ms, 1764 samples: an audio "
                            "interface's block, where one per 8 ms tick was nearly half of the rig.s messages)")
    arm: str = "main"
    tactile_sensor: str = "gelsight"
    wrench_sensor: str = "wrist"
    mic: str = "gripper"
    # While the arm moves, nothing in TactEx looks (segmentation captures with the arm home, the probe
    # takes its frames once a step has settled), yet the camera's renders are ~3/4 of the rig's wall time
    # and every frame is decoded again downstream. Fast mode, which is for throughput, slows both streams
    # during moves. The camera returns to its full rate once the arm has rested `camera_rest_after_s` (0.3 s
    # in fast mode). The gel's stream follows the joints instead (pressed into an object the controller ends
    # a move only after its 1.5 s settle timeout): slowed until they are at rest on two arm-state samples in a row,
    # the rule the sim arm driver ends a move by, then one frame on that very sample, so the probe's wait
    # for a frame taken after settling costs nothing (at 5 Hz without it a press step held 0.4 s against
    # the dataset's 0.23 s, and lying strawberries crept out from under the pad), then the full rate.
    # 1 Hz, not 5: a press step lasts ~0.24 s, so at 5 Hz most steps also sent a frame just before the
    # settling one that no one read, yet it was rendered (~10 ms of the rig's wall time), relayed and
    # judged for contact. Scenarios Sc1-Sc4, 2 scenes each, run alternately: 2.39 / 2.49 → 2.18 / 2.24 s per
    # object of wall time. The camera's moving rate went from 2 Hz to 1 as well: each of those frames is a fresh
    # render (~15 ms), by estimate ~8 % of the rig's time in the scenarios. 2.11 / 2.36 → 2.06 / 2.03 s per object.
    camera_hz_moving: float | None = Field(None, gt=0, description="camera rate while the arm moves; unset: "
                                           "camera_hz in realtime mode, 1 in fast mode")
    # The probe rests ~0.05 s between its steps. At the rest rate each of those rests sent a camera frame,
    # rendered anew (the arm had moved), relayed and routed, with no reader: fast mode waits 0.3 s first.
    camera_rest_after_s: float | None = Field(None, ge=0, description="the camera takes its rest rate once the "
                                              "arm has rested this long; unset: 0 in realtime mode, 0.3 in "
                                              "fast mode")
    tactile_hz_moving: float | None = Field(None, gt=0, description="tactile rate until the arm settles; "
                                            "unset: tactile_hz in realtime mode, 1 in fast mode")
    still_rad_s: float = Field(SimConfig.model_fields["still_rad_s"].default, gt=0,
                               description="joints slower than this count as at rest (the sim arm driver's "
                               "default: the gel's settling frame lands where the driver's wait ends)")

    @model_validator(mode="after")
    def _rates_per_mode(self) -> RigSettings:
        fast = self.mode == "fast"
        if self.camera_hz is None:
            self.camera_hz = FAST_CAMERA_HZ if fast else REALTIME_CAMERA_HZ
        if self.camera_hz_moving is None:
            self.camera_hz_moving = min(self.camera_hz, FAST_CAMERA_HZ_MOVING) if fast else self.camera_hz
        if self.camera_rest_after_s is None:
            self.camera_rest_after_s = FAST_CAMERA_REST_AFTER_S if fast else 0.0
        if self.tactile_hz is None:
            self.tactile_hz = FAST_TACTILE_HZ if fast else REALTIME_TACTILE_HZ
        if self.tactile_hz_moving is None:
            self.tactile_hz_moving = min(self.tactile_hz, FAST_TACTILE_HZ_MOVING) if fast else self.tactile_hz
        return self
