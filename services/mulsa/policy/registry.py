"""Every MULSA model by name (the method, its baselines and ablations) × a size profile (paper | cpu).

A model name fixes what the policy sees and how it fuses it; a profile fixes encoder and input size.
`paper` is the published configuration (ResNet-18 encoders, 7×7 stride-1 CoordConv stem, frames
resized to 105×140 and cropped to 96×128: a GPU model, ~240 ms per step on 2 CPU cores); `cpu` is the
shipped default (4-layer width-32 CNN encoders at 70×88 → 64×80, see reference/cpu_costs.md);
`cpu_keypoints` is `cpu` with a spatial-softmax keypoint head on its encoders, for precise alignment.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from services.mulsa.actions import num_classes
from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.model import MulsaPolicy

VAT = ("table", "audio", "tactile")


@dataclass(frozen=True)
class ModelSpec:
    summary: str
    modalities: tuple[str, ...] = VAT
    fusion: str = "attention"
    audio_mode: str = "full"


MODELS: dict[str, ModelSpec] = {
    "mulsa": ModelSpec("MULSA: table camera + audio + touch, multisensory self-attention (V+A+T)"),
    "concat": ModelSpec("Direct Concatenation baseline: V+A+T tokens concatenated, no attention", fusion="concat"),
    "lstm": ModelSpec("recurrent baseline (Du et al.-style): V+A+T per step → LSTM over the 6 steps", fusion="lstm"),
    "attn_modality": ModelSpec("V+A+T, attention across modalities within each time step only",
                               fusion="attention_modality"),
    "attn_time": ModelSpec("V+A+T, attention across time within each modality only", fusion="attention_time"),
    "v": ModelSpec("table camera only (V)", modalities=("table",)),
    "va": ModelSpec("table camera + audio (V+A)", modalities=("table", "audio")),
    "vt": ModelSpec("table camera + touch (V+T)", modalities=("table", "tactile")),
    "v_ft": ModelSpec("table camera + force-torque (6×7 joint torques) instead of audio and touch (seed §6)",
                      modalities=("table", "torques")),
    "v_wrist": ModelSpec("table + wrist camera (seed §7)", modalities=("table", "wrist")),
    "mulsa_wrist": ModelSpec("MULSA with the wrist camera too: table + wrist camera + audio + touch, attention",
                             modalities=("table", "wrist", "audio", "tactile")),
    "audio_magnitude": ModelSpec("V+A+T with magnitude-only audio: flat spectrum per window (seed §8)",
                                 audio_mode="magnitude"),
    "audio_frequency": ModelSpec("V+A+T with frequency-only audio: each window normalised (seed §8)",
                                 audio_mode="frequency"),
}

PROFILES: dict[str, dict[str, Any]] = {
    "paper": {"encoder": "resnet18", "resize": (105, 140), "crop": (96, 128)},
    "cpu": {"encoder": "cnn4", "encoder_width": 32, "resize": (70, 88), "crop": (64, 80)},
    # the CPU size with a keypoint head on its encoders (encoders.SmallCnnKeypointEncoder)
    "cpu_keypoints": {"encoder": "cnn4_keypoints", "encoder_width": 32, "resize": (70, 88), "crop": (64, 80)},
}


def make_config(model: str, task: str, profile: str = "cpu", **overrides: Any) -> PolicyConfig:
    """The configuration of registered model MODEL for TASK at PROFILE; keyword overrides win."""
    if model not in MODELS:
        raise ValueError(f"unknown MULSA model {model!r}; known: {', '.join(MODELS)}")
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; known: {', '.join(PROFILES)}")
    spec = MODELS[model]
    values: dict[str, Any] = {"model": model, "task": task, "num_actions": num_classes(task), "profile": profile,
                              "modalities": spec.modalities, "fusion": spec.fusion, "audio_mode": spec.audio_mode,
                              **PROFILES[profile], **overrides}
    return PolicyConfig(**values)


def build_policy(config: PolicyConfig) -> MulsaPolicy:
    return MulsaPolicy(config)
