"""One MULSA task world, stepped in lockstep with its commands: each accepted TCP target advances the
task exactly one control step (0.1 s of simulated time); nothing moves between commands.

`TaskWorld` is confined to one thread (MuJoCo's GL contexts are current in one thread only): the
service runs every call that touches the task on its single worker thread and reads only the
`Snapshot`s it returns.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mink
import numpy as np

from schemas.mulsa import TaskInfo, TaskReset
from services.core import BadRequest
from sim_rig.tasks import TASKS, task_config
from sim_rig.tasks.rig import WRIST_CAMERA, Observation, StepResult
from sim_rig.world import CAMERA_NAME


@dataclass
class Snapshot:
    """Everything published about one control step (or the reset), read on the worker thread."""

    observation: Observation
    time_s: float  # simulated time at the end of the step
    dt_s: float  # one control period
    step: int
    success: bool
    done: bool
    info: dict[str, float]
    tcp: mink.SE3  # measured
    joint_names: list[str]
    joint_positions: np.ndarray
    joint_velocities: np.ndarray
    gripper_width_m: float
    force: np.ndarray  # on the held object from everything but the fingers, TCP frame
    torque: np.ndarray
    intrinsics: dict[str, tuple[float, float, float, float]]  # MuJoCo camera → (fx, fy, cx, cy)


def _packing_info(task: Any) -> dict[str, float]:
    return {"bump_force_n": task.bump_force_n(), "peg_tilt_deg": task.peg_tilt_deg(),
            "peg_above_floor_mm": (task.peg_bottom_z() - task.floor_z) * 1000.0}


def _pouring_info(task: Any) -> dict[str, float]:
    return {"poured_g": task.landed_g(), "pour_error_g": task.landed_g() - task.config.target_g,
            "spilled_g": task.spilled_g(), "held_g": task.bed.grams, "tilt_deg": math.degrees(task.tilt())}


# task name → the privileged episode figures TaskState.info carries
EPISODE_INFO: dict[str, Callable[[Any], dict[str, float]]] = {"packing": _packing_info, "pouring": _pouring_info}


def _config(task: str, request: TaskReset, arm_stiffness: float) -> Any:
    if request.cup_shift_m is None:
        return task_config(task, arm_stiffness)
    try:
        return task_config(task, arm_stiffness, cup_shift_m=request.cup_shift_m)
    except ValueError:
        raise BadRequest(f"{task} has no fixed cup to shift (cup_shift_m is for pouring)") from None


class TaskWorld:
    def __init__(self, task: str, max_step_m: float, max_step_rad: float, arm_stiffness: float = 1.0) -> None:
        self.name = task
        self.arm_stiffness = arm_stiffness
        self.spec = TASKS[task]
        self.max_step_m, self.max_step_rad = max_step_m, max_step_rad
        self.task: Any = None
        self.request: TaskReset | None = None

    # --- worker thread ---------------------------------------------------------------------------
    def reset(self, request: TaskReset) -> tuple[TaskInfo, Snapshot]:
        """Build the episode for `request`, reset it and read its first observation."""
        config = _config(self.name, request, self.arm_stiffness)
        try:
            task = self.spec.make(request.variant, request.seed, config)
        except ValueError as exc:  # an unknown base, or start grams that are not a number
            raise BadRequest(f"cannot build {self.name} variant {request.variant!r}: {exc}") from exc
        if self.task is not None:
            self.task.close()
        self.task, self.request = task, request
        observation = task.reset()
        info = TaskInfo(task=self.name, variant=request.variant, seed=request.seed, num_actions=self.spec.num_actions,
                        control_hz=config.sensors.control_hz, max_steps=config.max_steps)
        return info, self._snapshot(observation, success=False, done=False)

    def step_to(self, target: mink.SE3) -> Snapshot:
        self.check(target)
        result: StepResult = self.task.step_to(target)
        return self._snapshot(result.observation, result.success, result.done)

    def close(self) -> None:
        if self.task is not None:
            self.task.close()
            self.task = None

    # --- checks and reads ----------------------------------------------------------------------
    def check(self, target: mink.SE3) -> None:
        """Lockstep takes small delta steps: refuse a target far from both the commanded and the
        measured TCP (the measured one lags the command while a contact blocks the arm)."""
        rig = self.task.rig
        gaps = [(float(np.linalg.norm(target.translation() - ref.translation())),
                 float(np.linalg.norm((ref.rotation().inverse() @ target.rotation()).log())))
                for ref in (rig.target, rig.tcp_pose())]
        if all(m > self.max_step_m or r > self.max_step_rad for m, r in gaps):
            m, r = min(gaps)
            raise BadRequest(f"target {m * 1000:.1f} mm / {math.degrees(r):.2f}° from the TCP: the task rig steps "
                             f"in lockstep and takes moves of at most {self.max_step_m * 1000:g} mm and "
                             f"{math.degrees(self.max_step_rad):g}° per control step",
                             details={"reason": "StepTooLarge", "distance_m": m, "rotation_rad": r})

    def _snapshot(self, observation: Observation, success: bool, done: bool) -> Snapshot:
        task, rig = self.task, self.task.rig
        names, positions, velocities = rig.joint_state()
        force, torque = rig.held_wrench()
        return Snapshot(observation=observation, time_s=float(rig.data.time), dt_s=rig.dt, step=task.steps,
                        success=success, done=done, info={**observation.extra, **EPISODE_INFO[self.name](task)},
                        tcp=rig.tcp_pose(), joint_names=names, joint_positions=positions,
                        joint_velocities=velocities, gripper_width_m=rig.gripper_width_m(), force=force,
                        torque=torque, intrinsics={c: rig.intrinsics(c) for c in (CAMERA_NAME, WRIST_CAMERA)})
