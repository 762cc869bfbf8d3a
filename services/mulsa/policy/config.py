"""One flat, serialisable description of a MULSA policy: what it sees, how it encodes and fuses it."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any

IMAGE_MODALITIES = ("table", "wrist", "tactile")
MODALITIES = ("table", "wrist", "audio", "tactile", "torques")  # token order in the layout
FUSIONS = ("attention", "attention_modality", "attention_time", "concat", "lstm")


@dataclass(frozen=True)
class PolicyConfig:
    model: str                      # registry name, e.g. "mulsa", "concat", "v_ft"
    task: str                       # "packing" | "pouring"
    num_actions: int
    profile: str                    # "paper" | "cpu" | "cpu_keypoints" (registry.PROFILES)
    modalities: tuple[str, ...]     # subset of MODALITIES, in layout order
    fusion: str = "attention"       # one of FUSIONS
    audio_mode: str = "full"        # "full" | "magnitude" | "frequency" (seed §8)
    encoder: str = "resnet18"       # image/audio encoder, see encoders.ENCODERS
    encoder_width: int = 32         # channels of the small CNN encoder
    resize: tuple[int, int] = (105, 140)   # H, W every frame is resized to
    crop: tuple[int, int] = (96, 128)      # H, W of the one crop per stack (8.5 % smaller)
    jitter: float = 0.2             # colour jitter (brightness, contrast, saturation) on camera frames
    frames: int = 6                 # history length: one frame every 0.5 s over 2.5 s
    mic: int = 1                    # audio channel: 0 gripper mic, 1 base/cup mic
    embed_dim: int = 128
    heads: int = 8
    hidden: int = 1024              # MLP width (two hidden layers)
    lstm_hidden: int = 512          # recurrent baseline only
    residual: bool = True           # attention output is added to its input tokens

    def __post_init__(self) -> None:
        unknown = [m for m in self.modalities if m not in MODALITIES]
        if unknown or not self.modalities:
            raise ValueError(f"modalities must be a non-empty subset of {MODALITIES}, got {self.modalities}")
        if list(self.modalities) != sorted(self.modalities, key=MODALITIES.index):
            raise ValueError(f"modalities must follow the layout order {MODALITIES}")
        if self.fusion not in FUSIONS:
            raise ValueError(f"unknown fusion {self.fusion!r}; expected one of {FUSIONS}")
        if self.crop[0] > self.resize[0] or self.crop[1] > self.resize[1]:
            raise ValueError(f"crop {self.crop} is larger than the resized frame {self.resize}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PolicyConfig:
        known = {f.name for f in fields(cls)}
        values = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items() if k in known}
        return cls(**values)
