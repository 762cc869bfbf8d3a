"""DAgger episodes (Ross et al. 2011): a trained policy drives, the scripted expert labels every state.

Behaviour cloning only ever sees states the expert visits. A policy a few millimetres off them (a peg
that reaches the hard slope 3 mm off centre) meets a touch it never saw labelled, and in the rig it took
such a touch for the left bump. Here the policy picks the executed action at every step, except with
probability `beta` (seeded per episode), where the expert's is executed; the stored label is always the
expert's. Training on expert and policy-driven episodes together is one DAgger iteration.

`prior_correction` lets the policy drive as it is deployed with `--prior-correction W`
(`services/mulsa/policy/prior.py`), so the states recorded are the ones that policy reaches.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Rollout:
    """Who drives an episode: the policy in `policy_dir` (deciding with prior-correction weight
    `prior_correction`), the expert with probability `beta`."""

    policy_dir: Path
    beta: float = 0.0
    prior_correction: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.beta <= 1.0:
            raise ValueError(f"beta must lie in [0, 1], got {self.beta}")
        if self.prior_correction < 0:
            raise ValueError(f"prior_correction must be >= 0, got {self.prior_correction}")

    def as_dict(self) -> dict:
        return {"policy_dir": str(self.policy_dir), "beta": self.beta, "prior_correction": self.prior_correction}

    @classmethod
    def from_dict(cls, values: dict) -> Rollout:
        """Inverse of `as_dict` (what crosses to a worker process)."""
        return cls(Path(values["policy_dir"]), values["beta"], values.get("prior_correction", 0.0))


class PolicyDriver:
    """Chooses each step's executed action for one episode (one policy, loaded once per driver).

    Build it before the process first renders with MuJoCo's EGL backend: importing torchvision (its triton
    import) after Mesa's EGL has rendered crashed the interpreter with a segmentation fault on this machine
    (`import torchvision` after two task resets; MuJoCo 4.0, Mesa EGL)."""

    def __init__(self, rollout: Rollout, task: str, seed: int) -> None:
        import torch

        from services.mulsa.history import EpisodeHistory  # here: history reads the dataset package
        from services.mulsa.policy.checkpoints import load_checkpoint
        from services.mulsa.policy.prior import logit_bias

        torch.set_num_threads(1)  # one worker, one core: workers run side by side
        self.model, self.card = load_checkpoint(rollout.policy_dir)
        self.history = EpisodeHistory(task, mic=self.model.config.mic)
        self.beta = rollout.beta
        self.prior_correction = rollout.prior_correction
        self.logit_bias = logit_bias(self.card, rollout.prior_correction)
        self.rng = np.random.default_rng(seed)
        self.policy_steps = 0

    def choose(self, observation: object, expert_label: int) -> int:
        """The action to execute at this step; the history takes the observation either way."""
        import torch

        from services.mulsa.history import Tick
        from services.mulsa.policy.predict import decide

        o = observation
        self.history.add(Tick(table=o.table, tactile=o.tactile, torques=o.torques, pose=o.pose, wrist=o.wrist),
                         o.audio[self.model.config.mic])
        if self.rng.random() < self.beta:
            return expert_label
        self.policy_steps += 1
        with torch.no_grad():
            return decide(self.model, self.history.sample(), self.logit_bias).label
