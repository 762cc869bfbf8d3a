"""Tiny contract samples from synthetic arrays, for shape and loop tests (real ones come from
`services.mulsa.datasets`). Frames follow the contract's timing: the stack of step t holds the frames of
steps t-25, t-20, ..., t, so neighbouring stacks share frames as recorded ones do."""

from __future__ import annotations

from typing import Any

import numpy as np

from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.registry import make_config

H, W = 24, 32          # native size of the synthetic frames
SMALL = {"resize": (20, 24), "crop": (16, 20)}


def small_config(model: str = "mulsa", task: str = "packing", profile: str = "cpu", **overrides: Any) -> PolicyConfig:
    return make_config(model, task, profile, **{**SMALL, **overrides})


def episode(task: str = "packing", index: int = 0, steps: int = 8, labels: list[int] | None = None,
            seed: int = 0) -> list[dict[str, Any]]:
    """One episode of `steps` control steps; the table frame's brightness encodes the step's label."""
    rng = np.random.default_rng(seed + 1000 * index)
    classes = 27 if task == "packing" else 9
    labels = labels if labels is not None else [int(x) for x in rng.integers(0, classes, steps)]
    per_step = {name: rng.integers(0, 256, (steps, H, W, 3), dtype=np.uint8) for name in ("table", "wrist", "tactile")}
    for t, label in enumerate(labels):
        per_step["table"][t, :, :, 0] = np.uint8(label * 255 // (classes - 1))
    sound = rng.standard_normal(steps * 1600 + 48000).astype(np.float32) * 0.1
    samples = []
    for t, label in enumerate(labels):
        times = [max(t - 5 * k, 0) for k in range(5, -1, -1)]  # t-25 … t, padded with frame 0
        end = 48000 + t * 1600
        samples.append({
            "task": task, "episode": index, "step": t,
            "table": per_step["table"][times], "wrist": per_step["wrist"][times],
            "tactile": per_step["tactile"][times], "tactile_first": per_step["tactile"][0],
            "audio": np.stack([sound[end - 48000: end], -sound[end - 48000: end]]),
            "torques": rng.standard_normal((6, 7)).astype(np.float32),
            "pose": rng.standard_normal(6).astype(np.float32),
            "action": int(label),
        })
    return samples
