"""Arm state, the motion primitives the arm service accepts, and what they return."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from schemas.base import Message, Pose, Stamp, Vector3
from schemas.sensors import TactileFrame


class JointState(Message):
    names: list[str]
    position: list[float] = Field(description="rad (revolute) or m (prismatic)")
    velocity: list[float] = Field(default_factory=list)
    effort: list[float] = Field(default_factory=list, description="N·m")


class ArmState(Message):
    stamp: Stamp
    arm: str
    joints: JointState
    tcp: Pose = Field(description="tool centre point in the base frame")
    moving: bool = False
    estopped: bool = False
    gripper_width_m: float | None = None


class MoveTo(Message):
    kind: Literal["move_to"] = "move_to"
    pose: Pose
    speed_mps: float = Field(0.1, gt=0, le=1.0)


class Probe(Message):
    """Approach above `target` at `hover_height_m`, descend to contact, record the press, retract."""

    kind: Literal["probe"] = "probe"
    target: Vector3 = Field(description="base frame, metres")
    hover_height_m: float = Field(0.08, gt=0)
    step_mm: float = Field(0.25, gt=0, description="press step after contact")
    press_frames: int = Field(8, ge=1, le=32)
    max_force_n: float = Field(15.0, gt=0)
    sensor: str = "gelsight"
    search_above_m: float | None = Field(None, ge=0, le=0.1, description="the stepped search starts this far above "
                                         "`target`; unset: the arm service's setting. A caller aiming at the "
                                         "object's measured top can start lower and save search steps")


class DeltaStep(Message):
    """A MULSA action: each axis moves by −δ, 0 or +δ."""

    kind: Literal["delta_step"] = "delta_step"
    dx_m: float = 0.0
    dy_m: float = 0.0
    dz_m: float = 0.0
    dyaw_rad: float = 0.0
    drot_rad: float = Field(0.0, description="rotation about the tool's pouring axis")


class Home(Message):
    kind: Literal["home"] = "home"


class Stop(Message):
    kind: Literal["stop"] = "stop"


ArmCommand = Annotated[MoveTo | Probe | DeltaStep | Home | Stop, Field(discriminator="kind")]


class ArmCommandRequest(Message):
    """Envelope so a single request key carries any primitive."""

    command: ArmCommand
    timeout_s: float = Field(30.0, gt=0)


class PressFrame(Message):
    frame: TactileFrame
    tcp: Pose
    depth_mm: float = Field(description="indentation past first contact; 0 for the reference")


class PressSequence(Message):
    """The probe's product: a reference frame then the press frames, with poses and timings."""

    sensor: str
    reference: PressFrame
    frames: list[PressFrame]
    contact_pose: Pose
    duration_s: float = Field(description="hover to retract, robot time")


class ArmResult(Message):
    kind: Literal["move_to", "probe", "delta_step", "home", "stop"]
    ok: bool = True
    final_state: ArmState | None = None
    press: PressSequence | None = None
    duration_s: float = 0.0


class EStop(Message):
    """Halt motion now. `engaged=False` releases the e-stop."""

    engaged: bool = True
    reason: str = ""
