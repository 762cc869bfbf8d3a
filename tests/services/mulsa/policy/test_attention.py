"""Per-modality attention aggregation (seed §3.1): sums over each modality's tokens."""

import pytest
import torch

from services.mulsa.policy.attention import modality_attention
from services.mulsa.policy.layout import token_layout
from tests.services.mulsa.policy.synthetic import small_config

LAYOUT = token_layout(small_config("mulsa"))  # 6 table, 6 audio, 6 tactile tokens


def test_shares_are_the_sums_over_each_modalitys_key_tokens() -> None:
    torch.manual_seed(0)
    scores = torch.softmax(torch.randn(3, 18, 18), dim=-1)
    shares = modality_attention(scores, LAYOUT)
    assert list(shares) == ["table", "audio", "tactile"]
    for b in range(3):
        for m, (lo, hi) in {"table": (0, 6), "audio": (6, 12), "tactile": (12, 18)}.items():
            explicit = sum(float(scores[b, q, k]) for q in range(18) for k in range(lo, hi)) / 18
            assert float(shares[m][b]) == pytest.approx(explicit, rel=1e-5)
        assert sum(float(s[b]) for s in shares.values()) == pytest.approx(1.0, rel=1e-5)


def test_all_attention_on_audio_gives_audio_everything() -> None:
    scores = torch.zeros(18, 18)
    scores[:, 6:12] = 1 / 6
    shares = modality_attention(scores, LAYOUT)
    assert float(shares["audio"]) == pytest.approx(1.0)
    assert float(shares["table"]) == float(shares["tactile"]) == 0.0


def test_half_on_touch_half_on_vision() -> None:
    scores = torch.zeros(18, 18)
    scores[:9, 12] = 1.0   # half of the queries look at the first touch token
    scores[9:, 0] = 1.0    # the rest at the first table frame
    shares = modality_attention(scores, LAYOUT)
    assert (float(shares["tactile"]), float(shares["table"]), float(shares["audio"])) == (0.5, 0.5, 0.0)


def test_shape_mismatch_is_refused() -> None:
    with pytest.raises(ValueError):
        modality_attention(torch.zeros(12, 12), LAYOUT)


def test_a_decision_carries_label_delta_and_attention_shares() -> None:
    from services.mulsa import actions
    from services.mulsa.policy.model import MulsaPolicy
    from services.mulsa.policy.predict import decide
    from tests.services.mulsa.policy.synthetic import episode

    torch.manual_seed(0)
    for model_name, task in (("mulsa", "pouring"), ("concat", "packing")):
        model = MulsaPolicy(small_config(model_name, task))
        decision = decide(model, episode(task, steps=1)[0])
        assert len(decision.probabilities) == actions.num_classes(task)
        assert sum(decision.probabilities) == pytest.approx(1.0, abs=1e-5)
        assert decision.label == max(range(len(decision.probabilities)), key=decision.probabilities.__getitem__)
        assert decision.delta == actions.delta(task, decision.label)
        if model_name == "mulsa":
            assert set(decision.attention) == {"table", "audio", "tactile"}
            assert sum(decision.attention.values()) == pytest.approx(1.0, abs=1e-5)
        else:
            assert decision.attention is None
