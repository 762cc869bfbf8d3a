"""The rig's own interface (DESIGN §4): scene control, the simulated clock, and privileged truth.

Device streams from the rig (camera, tactile, audio, scale, wrench, arm state) reuse the sensor and
arm models under `tactex/<robot>/rig/...` keys; the drivers in services/sensors and services/arm turn
them into the canonical topics. Truth lives under `rig/truth/**`: evaluation and tests only.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from schemas.base import Message, NDArray, Pose, Stamp


class GenerateScene(Message):
    seed: int = 0
    n_objects: int = Field(3, ge=1, le=20)
    kinds: list[str] = Field(default_factory=list, description="empty: any produce kind")
    reference_fraction: float = Field(0.0, ge=0.0, le=1.0)


class SceneLoad(Message):
    """Exactly one of: a shipped scene by name, a scene file's text (YAML or JSON), or a generator call."""

    name: str | None = None
    text: str | None = None
    generate: GenerateScene | None = None

    @model_validator(mode="after")
    def _one(self) -> SceneLoad:
        given = [v for v in (self.name, self.text, self.generate) if v is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of name, text, generate")
        return self


class SceneReset(Message):
    """Reload the current scene from its file: objects back at their start poses, time back to 0."""


class SceneInfo(Message):
    name: str
    seed: int
    objects: list[str]
    sim_time_s: float
    mujoco_version: str
    scene_yaml: str = Field(description="the resolved scene: complete, reproducible")


class SceneList(Message):
    scenes: list[str]


class SceneListQuery(Message):
    pass


class RigClock(Message):
    """The simulated clock; every rig timestamp is in this time."""

    stamp: Stamp
    sim_time_s: float
    mode: Literal["realtime", "fast"]
    real_time_factor: float = Field(description="simulated seconds per wall second, measured")


class TruthObject(Message):
    name: str
    kind: str
    ripeness: str | None
    shore00: float
    pose: Pose


class Truth(Message):
    stamp: Stamp
    scene: str
    objects: list[TruthObject]


class TruthQuery(Message):
    pass


class TruthMasksQuery(Message):
    """Privileged: exact per-object masks of a rig camera now (evaluation, tests, the oracle backend)."""

    camera: str = "table"


class TruthMasks(Message):
    stamp: Stamp
    scene: str
    camera: str
    instances: NDArray("int16", 2) = Field(description="H×W: 0 background, k + 1 = objects[k]")
    objects: list[str] = Field(description="scene object names, in instance order")
    kinds: list[str] = Field(description="their kinds, in the same order")


class RigArmMove(Message):
    """Drive the simulated arm's controller: a Cartesian tool pose (base frame) or joint positions."""

    pose: Pose | None = None
    tool_down: bool = Field(False, description="ignore pose.orientation: tool +z straight down, x away from "
                                               "the base axis (the probing posture the arm reaches without "
                                               "winding its wrist)")
    joints: list[float] | None = None
    speed_mps: float | None = Field(None, gt=0, le=1.0, description="None: the controller's working speed")
    accel_mps2: float | None = Field(None, gt=0, description="TCP acceleration; None: the controller's working "
                                     "acceleration (capped at the arm's maximum)")
    joint_speed_scale: float | None = Field(None, gt=0, le=1.0, description="a joint move's speed and "
                                            "acceleration, as a fraction of each joint's limits; None: the "
                                            "controller's default (0.3)")
    timeout_s: float = Field(30.0, gt=0)

    @model_validator(mode="after")
    def _one(self) -> RigArmMove:
        if (self.pose is None) == (self.joints is None):
            raise ValueError("give exactly one of pose, joints")
        return self


class RigArmStop(Message):
    pass


class RigArmMoveResult(Message):
    completed: bool = Field(description="False when a stop or a newer move cut this one short")
    tcp: Pose
    duration_s: float = Field(description="simulated seconds the move took")
