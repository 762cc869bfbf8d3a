"""MULSA demonstration datasets: scripted-expert episodes on the rig, recorded at the control rate.

`generate("mulsa-packing", out, episodes=N)` writes the dataset (layout in README.md);
`iter_samples(root, split)` yields the per-step samples the policy trains on.
"""

from services.mulsa.datasets.generate import DATASETS, GenerateResult, generate
from services.mulsa.datasets.samples import iter_samples

__all__ = ["DATASETS", "GenerateResult", "generate", "iter_samples"]
