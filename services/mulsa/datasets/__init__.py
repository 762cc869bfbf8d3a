"""MULSA demonstration datasets: scripted-expert episodes on the rig, recorded at the control rate.

`generate("mulsa-packing", out, episodes=N)` writes the dataset (LeRobotDataset v3 layout, README.md);
`iter_samples(root, split)` yields the per-step samples the policy trains on; `read_episodes(root)`,
`read_table(root, episode)` and `read_frames(root, stream, episode)` give back the recorded arrays.
"""

from services.mulsa.datasets.generate import DATASETS, GenerateResult, generate
from services.mulsa.datasets.index import read_episodes
from services.mulsa.datasets.samples import iter_samples
from services.mulsa.datasets.storage import read_frames, read_table

__all__ = ["DATASETS", "GenerateResult", "generate", "iter_samples", "read_episodes", "read_frames", "read_table"]
