"""Per-modality attention (seed §3.1): the 3N×3N score matrix summed over each modality's tokens."""

from __future__ import annotations

import torch

from services.mulsa.policy.layout import Token, layout_modalities


def modality_attention(scores: torch.Tensor, layout: tuple[Token, ...]) -> dict[str, torch.Tensor]:
    """Share of attention each modality receives, per sample: {modality: (B,)}, summing to 1.

    `scores` is (B, N, N) (or (N, N)) with rows = queries and columns = keys, each row a softmax
    (sums to 1). A modality's share is the sum of all scores on its key tokens, divided by the number
    of queries so the shares add up to 1.
    """
    if scores.shape[-1] != len(layout) or scores.shape[-2] != len(layout):
        raise ValueError(f"scores of shape {tuple(scores.shape)} do not match a layout of {len(layout)} tokens")
    received = scores.sum(dim=-2) / scores.shape[-2]  # (..., N): attention each key token gets
    shares = {}
    for modality in layout_modalities(layout):
        columns = torch.tensor([i for i, token in enumerate(layout) if token.modality == modality])
        shares[modality] = received.index_select(-1, columns.to(received.device)).sum(dim=-1)
    return shares
