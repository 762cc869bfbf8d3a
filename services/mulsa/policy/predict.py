"""One closed-loop decision from a contract sample: the action label, its end-effector delta, the class
probabilities and (for attention models) each modality's share of the attention. With ensemble members
(services.mulsa.policy.ensemble) the probabilities are the mean over the primary policy and them."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import torch

from services.mulsa import actions
from services.mulsa.policy.attention import modality_attention
from services.mulsa.policy.inputs import observation
from services.mulsa.policy.model import MulsaPolicy

if TYPE_CHECKING:
    from services.mulsa.policy.ensemble import Member


@dataclass(frozen=True)
class Decision:
    label: int
    delta: tuple[float, ...]              # packing (dx, dy, dz) m; pouring (dx m, dphi rad)
    probabilities: tuple[float, ...]
    attention: dict[str, float] | None    # modality → share of attention (sums to 1), None without attention


def _probabilities(logits: torch.Tensor, logit_bias: torch.Tensor | None) -> torch.Tensor:
    logits = logits.float()
    return torch.softmax(logits if logit_bias is None else logits + logit_bias, dim=0)


@torch.no_grad()
def decide(model: MulsaPolicy, sample: dict[str, Any], logit_bias: torch.Tensor | None = None,
           members: Sequence[Member] = ()) -> Decision:
    """Evaluation-mode inference on one control step (centre crop, no jitter). LOGIT_BIAS
    (`services.mulsa.policy.prior.logit_bias`) is added to the logits before the softmax and the argmax.
    MEMBERS decide on the same sample, each with its own bias; the label is the argmax of the mean."""
    model.eval()
    out = model(observation(sample, model.config))
    probabilities = _probabilities(out.logits[0], logit_bias)
    for member in members:
        member.model.eval()
        member_logits = member.model(observation(sample, member.model.config)).logits[0]
        probabilities = probabilities + _probabilities(member_logits, member.logit_bias)
    probabilities = probabilities / (1 + len(members))
    label = int(probabilities.argmax())
    shares = None
    if out.attention is not None:
        shares = {m: float(v[0]) for m, v in modality_attention(out.attention, model.layout).items()}
    return Decision(label, actions.delta(model.config.task, label), tuple(float(p) for p in probabilities), shares)
