"""MULSA tasks on the rig, mujoco_playground style: one package per task with `default_config()`, and a
registry mapping a task name to how to make an episode and its scripted expert.

    from sim_rig.tasks import TASKS
    spec = TASKS["packing"]
    task = spec.make("hard_slanted", seed=0)      # a variant: the base, or the pour's start weight
    expert = spec.expert(task)
    obs = task.reset()
    while True:
        result = task.step(expert.act())
        if result.done:
            break
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class TaskSpec:
    name: str
    num_actions: int
    variants: tuple[str, ...]  # the conditions a dataset cycles through
    make: Callable[..., Any]  # (variant, seed, config=None) → task
    expert: Callable[[Any], Any]  # task → expert with .act() → label
    default_config: Callable[[], Any]


def _packing() -> TaskSpec:
    from sim_rig.tasks import packing

    return TaskSpec("packing", 27, packing.BASE_KINDS, packing.PackingTask, packing.PackingExpert,
                    packing.default_config)


def _pouring() -> TaskSpec:
    from sim_rig.tasks import pouring

    return TaskSpec("pouring", 9, pouring.TRAIN_START_GRAMS, pouring.PouringTask.from_variant,
                    pouring.PouringExpert, pouring.default_config)


_BUILDERS: dict[str, Callable[[], TaskSpec]] = {"packing": _packing, "pouring": _pouring}


class _Registry(dict):
    """Name → TaskSpec, built on first use (a task's modules import MuJoCo)."""

    def __missing__(self, name: str) -> TaskSpec:
        try:
            builder = _BUILDERS[name]
        except KeyError:
            raise KeyError(f"unknown MULSA task {name!r}; known: {sorted(_BUILDERS)}") from None
        self[name] = spec = builder()
        return spec

    def names(self) -> list[str]:
        return sorted(_BUILDERS)


TASKS: _Registry = _Registry()


def task_config(task: str, arm_stiffness: float = 1.0, **fields: Any) -> Any:
    """TASK's `default_config()` with the arm's servo stiffness scaled (`SensorConfig.arm_stiffness`) and
    FIELDS (e.g. pouring's `cup_shift_m`) replaced."""
    config = TASKS[task].default_config()
    unknown = sorted(set(fields) - {f.name for f in dataclasses.fields(config)})
    if unknown:
        raise ValueError(f"{task} has no config field {', '.join(unknown)}")
    sensors = dataclasses.replace(config.sensors, arm_stiffness=arm_stiffness)
    return dataclasses.replace(config, sensors=sensors, **fields)


__all__ = ["TASKS", "TaskSpec", "task_config"]
