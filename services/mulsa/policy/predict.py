"""One closed-loop decision from a contract sample: the action label, its end-effector delta, the class
probabilities and (for attention models) each modality's share of the attention."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch

from services.mulsa import actions
from services.mulsa.policy.attention import modality_attention
from services.mulsa.policy.inputs import observation
from services.mulsa.policy.model import MulsaPolicy


@dataclass(frozen=True)
class Decision:
    label: int
    delta: tuple[float, ...]              # packing (dx, dy, dz) m; pouring (dx m, dphi rad)
    probabilities: tuple[float, ...]
    attention: dict[str, float] | None    # modality → share of attention (sums to 1), None without attention


@torch.no_grad()
def decide(model: MulsaPolicy, sample: dict[str, Any], logit_bias: torch.Tensor | None = None) -> Decision:
    """Evaluation-mode inference on one control step (centre crop, no jitter). LOGIT_BIAS
    (`services.mulsa.policy.prior.logit_bias`) is added to the logits before the softmax and the argmax."""
    model.eval()
    out = model(observation(sample, model.config))
    logits = out.logits[0].float()
    if logit_bias is not None:
        logits = logits + logit_bias
    probabilities = torch.softmax(logits, dim=0)
    label = int(probabilities.argmax())
    shares = None
    if out.attention is not None:
        shares = {m: float(v[0]) for m, v in modality_attention(out.attention, model.layout).items()}
    return Decision(label, actions.delta(model.config.task, label), tuple(float(p) for p in probabilities), shares)
