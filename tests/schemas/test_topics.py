"""The topic registry: one declaration per key, filled safely."""

from __future__ import annotations

import pytest

from schemas.topics import CAMERA_RGBD, HEALTH, QUERIES, TOPICS, alive_key, parse_alive_key


def test_keys_are_filled_and_missing_params_become_wildcards() -> None:
    assert CAMERA_RGBD.key("rig0", camera="table") == "tactex/rig0/sensors/camera/table/rgbd"
    assert CAMERA_RGBD.key("rig0") == "tactex/rig0/sensors/camera/*/rgbd"
    assert HEALTH.key("rig0", service="arm") == "tactex/rig0/health/arm/*"


@pytest.mark.parametrize("bad", ["a/b", "x*", "", "with space", "@alive"])
def test_values_must_be_single_key_chunks(bad: str) -> None:
    with pytest.raises(ValueError, match="key chunk"):
        CAMERA_RGBD.key("rig0", camera=bad)


def test_unknown_params_are_refused() -> None:
    with pytest.raises(ValueError, match="no placeholder"):
        CAMERA_RGBD.key("rig0", sensor="x")


def test_registry_names_and_keys_are_unique_and_namespaced() -> None:
    templates = [t.template for t in TOPICS.values()] + [q.template for q in QUERIES.values()]
    assert len(templates) == len(set(templates))
    assert all(t.startswith("tactex/{robot}/") for t in templates)


def test_alive_keys_round_trip() -> None:
    key = alive_key("rig0", "gateway", "ab12")
    assert key == "tactex/rig0/@alive/gateway/ab12"
    assert parse_alive_key(key) == ("rig0", "gateway", "ab12")
