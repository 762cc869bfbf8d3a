"""From one contract sample (see `services.mulsa.datasets.samples`) to the tensors a policy consumes.

Two stages, so a dataset can cache the costly deterministic part once and redo only the random part
per draw:
- `prepare_*`: tactile − first frame + 0.5 clamped to [0, 1] (at native size), resize of every frame
  to `config.resize`, log-mel of the chosen microphone split into one chunk per frame;
- `model_inputs`: one crop per stack (random when training, centre at evaluation), colour jitter on
  camera frames when training, conversion to float tensors.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import torch
from torchvision.transforms.v2 import functional as tvf

from services.mulsa.policy.audio import LogMel, split_chunks
from services.mulsa.policy.config import IMAGE_MODALITIES, PolicyConfig

CAMERAS = ("table", "wrist")  # colour jitter applies to these, not to the tactile difference images


def tactile_difference(frames: np.ndarray, first: np.ndarray) -> np.ndarray:
    """uint8 (..., H, W, 3) → uint8 image of frame − first frame + 0.5, clamped to [0, 1]."""
    diff = (frames.astype(np.float32) - first.astype(np.float32)) / 255.0 + 0.5
    return np.rint(np.clip(diff, 0.0, 1.0) * 255.0).astype(np.uint8)


def resize_frames(frames: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """uint8 (T, H, W, 3) → (T, h, w, 3); area interpolation (the frames are always shrunk)."""
    h, w = size
    if frames.shape[1:3] == (h, w):
        return np.ascontiguousarray(frames)
    return np.stack([cv2.resize(frame, (w, h), interpolation=cv2.INTER_AREA) for frame in frames])


def raw_frames(modality: str, sample: dict[str, Any], config: PolicyConfig) -> np.ndarray:
    frames = np.asarray(sample[modality])
    if frames.ndim != 4 or frames.shape[0] != config.frames:
        raise ValueError(f"{modality}: expected ({config.frames}, H, W, 3) frames, got shape {frames.shape}")
    return frames


def prepare_frames(modality: str, sample: dict[str, Any], config: PolicyConfig) -> np.ndarray:
    frames = raw_frames(modality, sample, config)
    if modality == "tactile":
        frames = tactile_difference(frames, np.asarray(sample["tactile_first"]))
    return resize_frames(frames, config.resize)


def prepare_audio(sample: dict[str, Any], config: PolicyConfig) -> np.ndarray:
    """(2, 48000) waveform → float32 (frames, 1, n_mels, 300 / frames) log-mel chunks of one mic."""
    waveform = torch.as_tensor(np.asarray(sample["audio"], dtype=np.float32)[config.mic])
    return split_chunks(LogMel(mode=config.audio_mode)(waveform), config.frames).numpy()


def prepare_torques(sample: dict[str, Any], config: PolicyConfig) -> np.ndarray:
    return np.asarray(sample["torques"], dtype=np.float32).reshape(config.frames, -1)


def prepare_sample(sample: dict[str, Any], config: PolicyConfig) -> dict[str, np.ndarray]:
    """The deterministic part for every modality the policy uses."""
    out: dict[str, np.ndarray] = {}
    for modality in config.modalities:
        if modality in IMAGE_MODALITIES:
            out[modality] = prepare_frames(modality, sample, config)
        elif modality == "audio":
            out[modality] = prepare_audio(sample, config)
        else:  # torques
            out[modality] = prepare_torques(sample, config)
    return out


def _crop_offsets(size: tuple[int, int], crop: tuple[int, int], generator: torch.Generator | None) -> tuple[int, int]:
    spare_h, spare_w = size[0] - crop[0], size[1] - crop[1]
    if generator is None:
        return spare_h // 2, spare_w // 2
    top = int(torch.randint(spare_h + 1, (1,), generator=generator))
    left = int(torch.randint(spare_w + 1, (1,), generator=generator))
    return top, left


def _jitter(stack: torch.Tensor, strength: float, generator: torch.Generator) -> torch.Tensor:
    # one brightness/contrast/saturation draw per stack, so the frames of a history stay consistent
    factors = 1.0 + (torch.rand(3, generator=generator) * 2 - 1) * strength
    stack = tvf.adjust_brightness(stack, float(factors[0]))
    stack = tvf.adjust_contrast(stack, float(factors[1]))
    return tvf.adjust_saturation(stack, float(factors[2]))


def image_tensor(frames: np.ndarray, modality: str, config: PolicyConfig,
                 generator: torch.Generator | None) -> torch.Tensor:
    """uint8 (T, h, w, 3) → float (T, 3, crop_h, crop_w) in [0, 1]; one crop for the whole stack."""
    top, left = _crop_offsets(frames.shape[1:3], config.crop, generator)
    window = frames[:, top: top + config.crop[0], left: left + config.crop[1]]
    stack = torch.from_numpy(np.ascontiguousarray(window)).permute(0, 3, 1, 2).float().div_(255.0)
    if generator is not None and modality in CAMERAS and config.jitter > 0:
        stack = _jitter(stack, config.jitter, generator)
    return stack


def model_inputs(prepared: dict[str, np.ndarray], config: PolicyConfig,
                 generator: torch.Generator | None = None) -> dict[str, torch.Tensor]:
    """Tensors for one sample (no batch axis); `generator` set = training augmentation."""
    out: dict[str, torch.Tensor] = {}
    for modality in config.modalities:
        if modality in IMAGE_MODALITIES:
            out[modality] = image_tensor(prepared[modality], modality, config, generator)
        else:
            out[modality] = torch.as_tensor(prepared[modality], dtype=torch.float32)
    return out


def observation(sample: dict[str, Any], config: PolicyConfig) -> dict[str, torch.Tensor]:
    """Evaluation-time inputs for one control step, with a batch axis of 1 (closed loop)."""
    return {k: v.unsqueeze(0) for k, v in model_inputs(prepare_sample(sample, config), config).items()}
