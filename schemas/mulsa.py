"""MULSA closed loop: the task rig's episode control and privileged episode state, and the policy
service's episodes, per-step decisions and status.

The task rig (`sim_rig.tasks.service`) runs one MULSA task world (packing or pouring) behind the same
rig device topics as the TactEx world, so the sensors and arm services drive it unchanged. The policy
service (`services.mulsa`) reads only the canonical sensor topics and commands the arm service; the
episode's outcome (`TaskState`) is rig truth that only evaluation reads.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from schemas.base import Message, Stamp

MulsaTask = Literal["packing", "pouring"]


class TaskReset(Message):
    """Start a new episode of the task rig's task: a variant (packing base, or pouring start grams) and seed."""

    variant: str = Field(description="packing: hard_slanted | soft_slanted | back_flat | left_flat; "
                                     "pouring: the held cup's start weight in grams, e.g. '60'")
    seed: int = 0
    cup_shift_m: float | None = Field(None, ge=0, le=0.02, description="pouring: shift the fixed cup by this "
                                                                        "much (test time 0.005–0.01); None: none")


class TaskInfo(Message):
    task: MulsaTask
    variant: str
    seed: int
    num_actions: int
    control_hz: float
    max_steps: int


class TaskState(Message):
    """Privileged: where the episode stands after each control step (evaluation and tests only)."""

    stamp: Stamp
    task: MulsaTask
    variant: str
    seed: int
    step: int = Field(ge=0)
    success: bool
    done: bool = Field(description="success, or the task's own end (step limit, pour finished)")
    info: dict[str, float] = Field(default_factory=dict, description="e.g. pour_error_g, poured_g, bump_force_n")


class PolicyStart(Message):
    """Run the loaded policy closed loop until stopped, e-stopped or `max_steps` control ticks."""

    episode: str = Field("episode", pattern=r"^[A-Za-z0-9_.-]+$")
    task: MulsaTask
    max_steps: int = Field(200, ge=1, le=10000)


class PolicyStop(Message):
    reason: str = "stopped"


PolicyState = Literal["idle", "running", "stopped", "failed"]
StopReason = Literal["stopped", "timeout", "estop", "error"]


class PolicyStatus(Message):
    state: PolicyState
    model_id: str
    task: MulsaTask
    episode: str | None = None
    steps: int = 0
    reason: StopReason | None = None
    message: str = ""


class PolicyStep(Message):
    """One control tick's decision, with each modality's share of the attention (seed §3.1)."""

    stamp: Stamp = Field(description="the observation's time (sim time on the rig)")
    episode: str
    step: int = Field(ge=0)
    label: int = Field(ge=0)
    delta: list[float] = Field(description="packing dx, dy, dz (m); pouring dx (m), dphi (rad)")
    probabilities: list[float]
    attention: dict[str, float] | None = Field(None, description="modality → share (sums to 1); None without attention")
    inference_ms: float = Field(ge=0)
