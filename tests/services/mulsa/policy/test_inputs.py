"""Preprocessing of one contract sample: tactile difference, one crop per stack, jitter on cameras only."""

import numpy as np
import torch

from services.mulsa.policy.inputs import model_inputs, observation, prepare_sample, tactile_difference
from tests.services.mulsa.policy.synthetic import episode, small_config


def test_tactile_difference_is_centred_at_half_and_clamped() -> None:
    first = np.full((2, 2, 3), 100, np.uint8)
    frames = np.stack([first, np.full_like(first, 255), np.zeros_like(first)])
    out = tactile_difference(frames, first)
    assert out.dtype == np.uint8
    assert (out[0] == 128).all()             # no change → 0.5
    assert (out[1] == 255).all()             # 155/255 + 0.5 > 1 → clamped
    assert (np.abs(out[2].astype(float) - (0.5 - 100 / 255) * 255) <= 0.5).all()
    assert (tactile_difference(np.full_like(first, 0), np.full_like(first, 255)) == 0).all()  # clamped


def test_observation_shapes_and_centre_crop() -> None:
    config = small_config("mulsa")
    sample = episode(steps=1)[0]
    obs = observation(sample, config)
    assert obs["table"].shape == (1, 6, 3, 16, 20) and obs["tactile"].shape == (1, 6, 3, 16, 20)
    assert obs["audio"].shape == (1, 6, 1, 64, 50)
    prepared = prepare_sample(sample, config)
    assert prepared["table"].shape == (6, 20, 24, 3)
    centre = torch.from_numpy(prepared["table"][:, 2:18, 2:22].copy()).permute(0, 3, 1, 2).float() / 255
    torch.testing.assert_close(obs["table"][0], centre)
    assert torch.equal(observation(sample, config)["table"], obs["table"])  # evaluation is deterministic


def test_one_random_crop_is_shared_by_all_frames_of_a_stack() -> None:
    config = small_config("vt", jitter=0.0)
    prepared = prepare_sample(episode(steps=1)[0], config)
    generator = torch.Generator().manual_seed(1)
    offsets = set()
    for _ in range(20):
        stack = model_inputs(prepared, config, generator)["tactile"]
        found = []
        for f in range(6):
            frame = torch.from_numpy(prepared["tactile"][f]).permute(2, 0, 1).float() / 255
            found.append({(top, left) for top in range(5) for left in range(5)
                          if torch.equal(frame[:, top: top + 16, left: left + 20], stack[f])})
        common = set.intersection(*found)
        assert common, "frames of one stack were cropped at different places"
        offsets |= common
    assert len(offsets) > 3  # and the crop does move between draws


def test_jitter_changes_cameras_but_not_touch() -> None:
    config = small_config("mulsa", jitter=0.2)
    prepared = prepare_sample(episode(steps=1)[0], config)
    a = model_inputs(prepared, config, torch.Generator().manual_seed(5))
    no_jitter = model_inputs(prepared, small_config("mulsa", jitter=0.0), torch.Generator().manual_seed(5))
    assert not torch.equal(a["table"], no_jitter["table"])
    assert torch.equal(a["tactile"], no_jitter["tactile"])
    assert torch.equal(a["audio"], no_jitter["audio"])
