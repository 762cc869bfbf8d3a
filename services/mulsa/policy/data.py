"""A torch Dataset over contract samples (the output of `services.mulsa.datasets.samples.iter_samples`).

The deterministic preprocessing runs once, when the dataset is built, and its result is held in RAM
compactly: the frame stacks of neighbouring control steps share 5 of their 6 frames, so every distinct
resized frame is stored once per episode and each sample keeps indices into that store. Log-mel
chunks are kept as float16. Crops and colour jitter are drawn per item from the dataset's generator.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from typing import Any

import numpy as np
import torch
from torch.utils.data import Dataset, WeightedRandomSampler

from services.mulsa.policy.config import IMAGE_MODALITIES, PolicyConfig
from services.mulsa.policy.inputs import (
    model_inputs,
    prepare_audio,
    prepare_torques,
    raw_frames,
    resize_frames,
    tactile_difference,
)


class PolicyDataset(Dataset):
    def __init__(self, samples: Iterable[dict[str, Any]], config: PolicyConfig, augment: bool = False,
                 seed: int = 0) -> None:
        self.config = config
        self.augment = augment
        self.generator = torch.Generator().manual_seed(seed)
        self._frames: dict[str, list[np.ndarray]] = {m: [] for m in config.modalities if m in IMAGE_MODALITIES}
        self._frame_ids: dict[tuple[str, int, bytes], int] = {}
        self._items: list[dict[str, np.ndarray]] = []
        labels = []
        for sample in samples:
            if sample["task"] != config.task:
                raise ValueError(f"sample of task {sample['task']!r} in a {config.task!r} dataset")
            self._items.append(self._compact(sample))
            labels.append(int(sample["action"]))
        self.labels = np.asarray(labels, dtype=np.int64)
        if self.labels.size and (self.labels.min() < 0 or self.labels.max() >= config.num_actions):
            raise ValueError(f"action labels outside [0, {config.num_actions})")

    def _frame_id(self, modality: str, episode: int, frame: np.ndarray, first: np.ndarray | None) -> int:
        key = (modality, episode, hashlib.blake2b(frame.tobytes(), digest_size=16).digest())
        index = self._frame_ids.get(key)
        if index is None:
            image = tactile_difference(frame, first) if first is not None else frame
            index = len(self._frames[modality])
            self._frames[modality].append(resize_frames(image[None], self.config.resize)[0])
            self._frame_ids[key] = index
        return index

    def _compact(self, sample: dict[str, Any]) -> dict[str, np.ndarray]:
        item: dict[str, np.ndarray] = {}
        episode = int(sample["episode"])
        for modality in self.config.modalities:
            if modality in IMAGE_MODALITIES:
                first = np.asarray(sample["tactile_first"]) if modality == "tactile" else None
                frames = raw_frames(modality, sample, self.config)
                item[modality] = np.array([self._frame_id(modality, episode, f, first) for f in frames])
            elif modality == "audio":
                item[modality] = prepare_audio(sample, self.config).astype(np.float16)
            else:
                item[modality] = prepare_torques(sample, self.config)
        return item

    def __len__(self) -> int:
        return len(self._items)

    def prepared(self, index: int) -> dict[str, np.ndarray]:
        item = self._items[index]
        return {m: np.stack([self._frames[m][i] for i in v]) if m in self._frames else v.astype(np.float32)
                for m, v in item.items()}

    def __getitem__(self, index: int) -> tuple[dict[str, torch.Tensor], int]:
        generator = self.generator if self.augment else None
        return model_inputs(self.prepared(index), self.config, generator), int(self.labels[index])

    def class_counts(self) -> np.ndarray:
        return np.bincount(self.labels, minlength=self.config.num_actions)

    def balanced_sampler(self, seed: int = 0, num_samples: int | None = None) -> WeightedRandomSampler:
        """Inverse class-frequency sampling, as MULSA trains: every present class drawn equally often;
        NUM_SAMPLES draws per pass (default: the dataset's length)."""
        counts = self.class_counts()
        weights = 1.0 / counts[self.labels]
        return WeightedRandomSampler(torch.as_tensor(weights, dtype=torch.double),
                                     num_samples=num_samples or len(self),
                                     replacement=True, generator=torch.Generator().manual_seed(seed))

    def stored_frames(self) -> int:
        return sum(len(frames) for frames in self._frames.values())
