"""A MULSA policy: per-modality encoders → tokens in the layout order → fusion → action logits."""

from __future__ import annotations

from typing import NamedTuple

import torch
from torch import nn

from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.encoders import ForceTorqueEncoder, image_encoder
from services.mulsa.policy.fusion import FUSIONS
from services.mulsa.policy.layout import token_layout

# modality → the encoder it runs through (both cameras share one vision encoder, as in MULSA)
ENCODER_OF = {"table": "vision", "wrist": "vision", "tactile": "tactile", "audio": "audio", "torques": "torques"}
IN_CHANNELS = {"vision": 3, "tactile": 3, "audio": 1}


class PolicyOutput(NamedTuple):
    logits: torch.Tensor              # (B, num_actions)
    attention: torch.Tensor | None    # (B, N, N) head-averaged self-attention scores, or None


class MulsaPolicy(nn.Module):
    def __init__(self, config: PolicyConfig) -> None:
        super().__init__()
        self.config = config
        self.layout = token_layout(config)
        self.encoders = nn.ModuleDict()
        for modality in config.modalities:
            name = ENCODER_OF[modality]
            if name in self.encoders:
                continue
            if name == "torques":
                self.encoders[name] = ForceTorqueEncoder(steps=config.frames, embed_dim=config.embed_dim)
            else:
                self.encoders[name] = image_encoder(config.encoder, IN_CHANNELS[name], config.embed_dim,
                                                    config.encoder_width)
        self.fusion = FUSIONS[config.fusion](config, self.layout)

    def tokens(self, inputs: dict[str, torch.Tensor]) -> torch.Tensor:
        """(B, N, D) embeddings in layout order."""
        parts = []
        for modality in self.config.modalities:
            x = inputs[modality]
            encoder = self.encoders[ENCODER_OF[modality]]
            if modality == "torques":
                parts.append(encoder(x).unsqueeze(1))
            else:  # (B, T, C, H, W): every frame / audio chunk is one token
                b, t = x.shape[:2]
                parts.append(encoder(x.flatten(0, 1)).view(b, t, -1))
        return torch.cat(parts, dim=1)

    def forward(self, inputs: dict[str, torch.Tensor]) -> PolicyOutput:
        logits, attention = self.fusion(self.tokens(inputs))
        return PolicyOutput(logits, attention)


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())
