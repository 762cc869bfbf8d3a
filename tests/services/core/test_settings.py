"""Settings come from the environment with the documented prefixes."""

from __future__ import annotations

import json

import pytest

from services.core import CoreSettings


def test_endpoint_lists_accept_commas_and_json(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("TACTEX_ZENOH_CONNECT", "tcp/a:7447, tcp/b:7447")
    assert CoreSettings().zenoh_connect == ["tcp/a:7447", "tcp/b:7447"]
    monkeypatch.setenv("TACTEX_ZENOH_CONNECT", '["tcp/c:1"]')
    assert CoreSettings().zenoh_connect == ["tcp/c:1"]


def test_zenoh_config_has_explicit_endpoints_and_no_multicast() -> None:
    config = json.loads(CoreSettings(zenoh_connect=["tcp/r:7447"]).zenoh_config_json())
    assert config["mode"] == "client"
    assert config["connect"]["endpoints"] == ["tcp/r:7447"]
    assert config["scouting"]["multicast"]["enabled"] is False


def test_robot_id_must_be_a_key_chunk() -> None:
    with pytest.raises(ValueError):
        CoreSettings(robot_id="a/b")
