"""Run one expert episode on the rig and collect its synchronised streams at the control rate (or a DAgger
episode, `dagger.py`: a policy drives and the expert labels).

Step t holds the observation the policy sees at t (images, tactile, scale, torques, pose, and the
audio of the control period that ended there) and the expert's action label at t. Audio is kept at
44.1 kHz, 4410 samples per step, channel 0 the gripper microphone and 1 the base/cup microphone.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from services.mulsa.datasets.dagger import PolicyDriver, Rollout
from services.mulsa.datasets.episodes import EpisodePlan
from sim_rig.tasks import TASKS


@dataclass
class EpisodeRecord:
    plan: EpisodePlan
    frames: dict[str, np.ndarray]  # table / wrist / tactile: T×H×W×3 uint8
    table: dict[str, np.ndarray]  # per-step arrays, length T
    audio: np.ndarray  # 2 × (T·4410) float32
    meta: dict = field(default_factory=dict)


def record_episode(plan: EpisodePlan, config: object | None = None, rollout: Rollout | None = None) -> EpisodeRecord:
    """The expert's episode; with `rollout`, a DAgger episode: the policy drives, the expert labels."""
    spec = TASKS[plan.task]
    t0 = time.perf_counter()
    # the driver first: torch must load before the task's first EGL render (PolicyDriver says why)
    driver = None if rollout is None else PolicyDriver(rollout, plan.task, plan.seed)
    task = spec.make(plan.variant, plan.seed, config)
    try:
        obs = task.reset()
        expert = spec.expert(task)
        steps: list[tuple[object, int]] = []
        success = False
        while True:
            label = int(expert.act())
            steps.append((obs, label))
            result = task.step(label if driver is None else driver.choose(obs, label))
            obs = result.observation
            if result.done:
                success = bool(result.success)
                break
        summary = task.summary() if hasattr(task, "summary") else {}
    finally:
        task.close()
    observations = [o for o, _ in steps]
    frames = {k: np.stack([getattr(o, k) for o in observations]) for k in ("table", "wrist", "tactile")}
    t_count = len(steps)
    table = {
        "action": np.array([a for _, a in steps], np.int16),
        "pose": np.stack([o.pose for o in observations]).astype(np.float32),
        "torques": np.stack([o.torques for o in observations]).astype(np.float32),
        "scale_g": np.array([o.scale_g for o in observations], np.float32),
        "shear_mm": np.stack([o.shear_mm for o in observations]).astype(np.float32),
        "time_s": (np.arange(t_count) / spec.default_config().sensors.control_hz).astype(np.float32),
        "success": np.array([False] * (t_count - 1) + [success]),
    }
    extra_keys = sorted({k for o in observations for k in o.extra})
    for key in extra_keys:  # privileged per-step truth (bump force, poured grams, …), prefixed `truth_`
        table[f"truth_{key}"] = np.array([o.extra.get(key, np.nan) for o in observations], np.float32)
    audio = np.concatenate([o.audio for o in observations], axis=1).astype(np.float32)
    meta = {**plan.as_dict(), "length": t_count, "success": success, "seconds": round(time.perf_counter() - t0, 3),
            **summary, "driver": "expert" if driver is None else "policy"}
    if driver is not None:
        meta.update(policy=driver.card.get("model"), policy_sha256=driver.card.get("weights_sha256"),
                    beta=driver.beta, prior_correction=driver.prior_correction,
                    policy_steps=driver.policy_steps)
    return EpisodeRecord(plan, frames, table, audio, meta)
