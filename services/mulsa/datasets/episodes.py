"""Which episodes a dataset holds: task variant, seed and split of episode i, from the dataset seed alone
(so any worker count, and any resumed run, plans the same episodes)."""

from __future__ import annotations

import zlib
from dataclasses import asdict, dataclass

import numpy as np

VAL_EVERY = 5  # every 5th episode of each variant is held out for validation


@dataclass(frozen=True)
class EpisodePlan:
    index: int
    task: str
    variant: str
    seed: int
    split: str

    def as_dict(self) -> dict:
        return asdict(self)


def plan(task: str, variants: tuple[str, ...], episodes: int, seed: int = 0) -> list[EpisodePlan]:
    """Episode i runs variant i mod len(variants) (so bases/start weights are balanced)."""
    out = []
    for i in range(episodes):
        draw = np.random.SeedSequence([seed, zlib.crc32(task.encode()), i]).generate_state(1)[0]
        split = "val" if (i // len(variants)) % VAL_EVERY == VAL_EVERY - 1 else "train"
        out.append(EpisodePlan(i, task, str(variants[i % len(variants)]), int(draw & 0x7FFFFFFF), split))
    return out
