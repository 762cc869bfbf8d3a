"""Token layout and output shapes of every registered model, in every profile (small inputs)."""

import pytest
import torch

from services.mulsa.policy.attention import modality_attention
from services.mulsa.policy.inputs import observation
from services.mulsa.policy.layout import Token
from services.mulsa.policy.model import MulsaPolicy, count_parameters
from services.mulsa.policy.registry import MODELS, make_config
from tests.services.mulsa.policy.synthetic import episode, small_config


def _batch(samples, config):
    inputs = [observation(s, config) for s in samples]
    return {k: torch.cat([x[k] for x in inputs]) for k in inputs[0]}


def _check_outputs(model: str, task: str, profile: str) -> None:
    torch.manual_seed(0)
    config = small_config(model, task, profile)
    policy = MulsaPolicy(config).eval()
    batch = _batch(episode(task, steps=2), config)
    with torch.no_grad():
        tokens = policy.tokens(batch)
        out = policy(batch)
    n = len(policy.layout)
    assert n == sum(1 if m == "torques" else 6 for m in config.modalities)
    assert tokens.shape == (2, n, 128)
    assert out.logits.shape == (2, 27 if task == "packing" else 9)
    assert torch.isfinite(out.logits).all()
    if config.fusion.startswith("attention"):
        assert out.attention is not None and out.attention.shape == (2, n, n)
        torch.testing.assert_close(out.attention.sum(-1), torch.ones(2, n))
    else:
        assert out.attention is None


@pytest.mark.parametrize("model", list(MODELS))
def test_every_model_gives_tokens_logits_and_attention(model: str) -> None:
    _check_outputs(model, "packing", "cpu")


@pytest.mark.parametrize("model", ["mulsa", "lstm", "v_ft"])
def test_pouring_heads_have_nine_actions(model: str) -> None:
    _check_outputs(model, "pouring", "cpu")


@pytest.mark.parametrize("model", ["mulsa_wrist", "v_ft"])
def test_the_keypoint_profile_runs(model: str) -> None:
    _check_outputs(model, "packing", "cpu_keypoints")


@pytest.mark.slow
@pytest.mark.parametrize("model", ["mulsa", "concat", "lstm", "v_ft", "v_wrist"])  # each encoder/fusion once
def test_the_paper_profile_runs(model: str) -> None:
    _check_outputs(model, "pouring" if model == "mulsa" else "packing", "paper")


def test_mulsa_has_the_paper_token_layout() -> None:
    policy = MulsaPolicy(small_config("mulsa"))
    assert len(policy.layout) == 18
    assert policy.layout[:6] == tuple(Token("table", t) for t in range(6))
    assert policy.layout[6:12] == tuple(Token("audio", t) for t in range(6))
    assert policy.layout[12:] == tuple(Token("tactile", t) for t in range(6))
    assert policy.fusion.head[0].in_features == 18 * 128 == 2304
    assert [m.out_features for m in policy.fusion.head if isinstance(m, torch.nn.Linear)] == [1024, 1024, 27]
    assert policy.fusion.attention.num_heads == 8


@pytest.mark.slow
def test_paper_encoders_are_coordconv_resnet18_with_a_stride_one_stem() -> None:
    policy = MulsaPolicy(make_config("mulsa", "packing", "paper"))
    vision, audio = policy.encoders["vision"], policy.encoders["audio"]
    stem = vision.trunk[0].conv
    assert (stem.in_channels, stem.kernel_size, stem.stride) == (5, (7, 7), (1, 1))
    assert audio.trunk[0].conv.in_channels == 3
    assert vision.project.in_features == 512 and vision.project.out_features == 128
    assert 36e6 < count_parameters(policy) < 38e6  # reference/cpu_costs.md: 37 M
    assert 3.4e6 < count_parameters(MulsaPolicy(make_config("mulsa", "packing", "cpu"))) < 3.8e6  # 3.6 M


def test_both_cameras_share_one_vision_encoder() -> None:
    policy = MulsaPolicy(small_config("v_wrist"))
    assert set(policy.encoders) == {"vision"}
    assert [t.modality for t in policy.layout] == ["table"] * 6 + ["wrist"] * 6


def test_force_torque_is_one_token_from_four_1d_convs() -> None:
    policy = MulsaPolicy(small_config("v_ft"))
    assert policy.layout[-1] == Token("torques", None) and len(policy.layout) == 7
    convs = [m for m in policy.encoders["torques"].convs if isinstance(m, torch.nn.Conv1d)]
    assert [c.out_channels for c in convs] == [16, 32, 64, 64]


@pytest.mark.parametrize(("model", "blocked"), [
    ("attn_modality", lambda q, k: q.time != k.time),
    ("attn_time", lambda q, k: q.modality != k.modality),
])
def test_restricted_attention_never_looks_outside_its_group(model, blocked) -> None:
    torch.manual_seed(0)
    config = small_config(model)
    policy = MulsaPolicy(config).eval()
    with torch.no_grad():
        scores = policy(_batch(episode(steps=1), config)).attention[0]
    for i, q in enumerate(policy.layout):
        for j, k in enumerate(policy.layout):
            if blocked(q, k):
                assert scores[i, j] == 0
    assert (scores > 0).sum() == sum(not blocked(q, k) for q in policy.layout for k in policy.layout)
    assert sum(modality_attention(scores, policy.layout).values()).item() == pytest.approx(1.0)


def test_unknown_names_are_refused() -> None:
    with pytest.raises(ValueError, match="unknown MULSA model"):
        make_config("transformer", "packing")
    with pytest.raises(ValueError, match="unknown profile"):
        make_config("mulsa", "packing", "gpu")
    with pytest.raises(ValueError, match="unknown MULSA task"):
        make_config("mulsa", "stacking")
