"""The policy Dataset over contract samples: same tensors as direct preprocessing, shared frames stored
once, inverse-frequency sampling."""

import numpy as np
import pytest

from services.mulsa.policy.data import PolicyDataset
from services.mulsa.policy.inputs import prepare_sample
from tests.services.mulsa.policy.synthetic import episode, small_config


def test_items_match_direct_preprocessing_and_frames_are_stored_once() -> None:
    config = small_config("mulsa")
    samples = episode(steps=12)
    dataset = PolicyDataset(samples, config)
    assert len(dataset) == 12
    # 12 steps, frames every 5 steps: the stacks use only the distinct frames of steps 0..11
    distinct = {s for t in range(12) for s in (max(t - 5 * k, 0) for k in range(6))}
    assert dataset.stored_frames() == 2 * len(distinct)  # table and tactile
    for i in (0, 7, 11):
        direct = prepare_sample(samples[i], config)
        stored = dataset.prepared(i)
        for modality in ("table", "tactile"):
            assert np.array_equal(stored[modality], direct[modality])
        np.testing.assert_allclose(stored["audio"], direct["audio"], atol=2e-2, rtol=2e-3)  # float16 cache
        inputs, label = dataset[i]
        assert label == samples[i]["action"]
        assert inputs["table"].shape == (6, 3, 16, 20)


def test_episodes_do_not_share_frames_even_when_identical() -> None:
    config = small_config("v")
    a, b = episode(index=0, steps=3), episode(index=1, steps=3)
    for sample in b:  # same pixels, other episode
        sample["table"] = a[0]["table"]
    dataset = PolicyDataset(a + b, config)
    # episode 0 uses its frames 0, 1, 2; episode 1 only a copy of episode 0's frame 0, stored again
    assert dataset.stored_frames() == 3 + 1


def test_balanced_sampler_draws_rare_classes_as_often_as_common_ones() -> None:
    labels = [0] * 30 + [5] * 3 + [7] * 3
    dataset = PolicyDataset(episode("pouring", steps=36, labels=labels), small_config("v", "pouring"))
    drawn = np.bincount(dataset.labels[list(dataset.balanced_sampler(seed=1))], minlength=9)
    for seed in range(2, 32):
        drawn += np.bincount(dataset.labels[list(dataset.balanced_sampler(seed=seed))], minlength=9)
    shares = drawn[[0, 5, 7]] / drawn.sum()
    assert drawn.sum() == 31 * 36
    assert np.all(np.abs(shares - 1 / 3) < 0.06)


def test_samples_of_the_other_task_or_bad_labels_are_refused() -> None:
    with pytest.raises(ValueError, match="task"):
        PolicyDataset(episode("pouring", steps=1), small_config("v", "packing"))
    bad = episode("pouring", steps=1)
    bad[0]["action"] = 9
    with pytest.raises(ValueError, match="labels"):
        PolicyDataset(bad, small_config("v", "pouring"))


def test_samples_per_epoch_sets_the_number_of_draws() -> None:
    dataset = PolicyDataset(episode("pouring", steps=5), small_config("v", "pouring"))
    assert len(list(dataset.balanced_sampler(seed=0, num_samples=17))) == 17
    assert len(list(dataset.balanced_sampler(seed=0))) == 5
