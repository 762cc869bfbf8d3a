"""Token layout: which modality and time step each of the fused tokens holds, and masks built from it.

Tokens are modality-major in the order of `config.MODALITIES`: MULSA's 18 tokens are table t0..t5,
audio t0..t5, tactile t0..t5. The force-torque stack is one token with no time step (seed §6).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from services.mulsa.policy.config import PolicyConfig

UNTIMED = ("torques",)  # modalities encoded as a single token over the whole history


@dataclass(frozen=True)
class Token:
    modality: str
    time: int | None  # None: spans the whole history


def token_layout(config: PolicyConfig) -> tuple[Token, ...]:
    tokens: list[Token] = []
    for modality in config.modalities:
        if modality in UNTIMED:
            tokens.append(Token(modality, None))
        else:
            tokens.extend(Token(modality, t) for t in range(config.frames))
    return tuple(tokens)


def _same_time(a: Token, b: Token) -> bool:
    return a.time is None or b.time is None or a.time == b.time


def _same_modality(a: Token, b: Token) -> bool:
    return a.modality == b.modality


# fusion name → which key tokens a query token may attend to (None: all of them)
_ALLOWED = {
    "attention": None,
    "attention_modality": _same_time,  # across modalities within one time step
    "attention_time": _same_modality,  # across time within one modality
}


def attention_mask(fusion: str, layout: tuple[Token, ...]) -> torch.Tensor | None:
    """Boolean (N, N) mask, True where a query (row) may NOT attend to a key (column)."""
    allowed = _ALLOWED.get(fusion)
    if allowed is None:
        return None
    return torch.tensor([[not allowed(q, k) for k in layout] for q in layout], dtype=torch.bool)


def layout_modalities(layout: tuple[Token, ...]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(token.modality for token in layout))
