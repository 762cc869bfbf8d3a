"""Fusion heads over the (B, N, D) tokens → action logits (and attention scores where there are any).

MULSA: one 8-head self-attention layer (optionally restricted to modalities or to time by a mask),
tokens concatenated → MLP 1024–1024 → actions. Baselines: direct concatenation (no attention) and an
LSTM over the time steps (recurrent fusion in the style of Du et al., "Play it by Ear").
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import nn

from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.layout import Token, attention_mask


def action_head(in_dim: int, hidden: int, num_actions: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(in_dim, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, hidden),
                         nn.ReLU(inplace=True), nn.Linear(hidden, num_actions))


FusionOutput = tuple[torch.Tensor, torch.Tensor | None]  # logits (B, A), attention (B, N, N) or None


class AttentionFusion(nn.Module):
    def __init__(self, config: PolicyConfig, layout: tuple[Token, ...]) -> None:
        super().__init__()
        self.residual = config.residual
        self.attention = nn.MultiheadAttention(config.embed_dim, config.heads, batch_first=True)
        mask = attention_mask(config.fusion, layout)
        self.register_buffer("mask", mask, persistent=False)
        self.head = action_head(len(layout) * config.embed_dim, config.hidden, config.num_actions)

    def forward(self, tokens: torch.Tensor) -> FusionOutput:
        mixed, scores = self.attention(tokens, tokens, tokens, attn_mask=self.mask, need_weights=True,
                                       average_attn_weights=True)
        if self.residual:
            mixed = mixed + tokens
        return self.head(mixed.flatten(1)), scores


class ConcatFusion(nn.Module):
    def __init__(self, config: PolicyConfig, layout: tuple[Token, ...]) -> None:
        super().__init__()
        self.head = action_head(len(layout) * config.embed_dim, config.hidden, config.num_actions)

    def forward(self, tokens: torch.Tensor) -> FusionOutput:
        return self.head(tokens.flatten(1)), None


class LstmFusion(nn.Module):
    """Per time step the tokens of all modalities are concatenated; an LSTM runs over the steps and its
    last hidden state feeds the action MLP. A history-wide token (force-torque) joins every step."""

    def __init__(self, config: PolicyConfig, layout: tuple[Token, ...]) -> None:
        super().__init__()
        self.steps = config.frames
        timed = [[i for i, t in enumerate(layout) if t.time == step] for step in range(self.steps)]
        untimed = [i for i, t in enumerate(layout) if t.time is None]
        order = torch.tensor([i for step in timed for i in step + untimed])
        self.register_buffer("order", order, persistent=False)
        per_step = len(timed[0]) + len(untimed)
        self.lstm = nn.LSTM(per_step * config.embed_dim, config.lstm_hidden, batch_first=True)
        self.head = action_head(config.lstm_hidden, config.hidden, config.num_actions)

    def forward(self, tokens: torch.Tensor) -> FusionOutput:
        steps = tokens.index_select(1, self.order).reshape(tokens.shape[0], self.steps, -1)
        out, _ = self.lstm(steps)
        return self.head(out[:, -1]), None


FUSIONS: dict[str, Callable[[PolicyConfig, tuple[Token, ...]], nn.Module]] = {
    "attention": AttentionFusion,
    "attention_modality": AttentionFusion,
    "attention_time": AttentionFusion,
    "concat": ConcatFusion,
    "lstm": LstmFusion,
}
