"""compose.yaml validates with docker-compose (CI installs it and sets TACTEX_REQUIRE_COMPOSE=1)."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest
import yaml

from services.core.supervisor import SERVICE_MODULES
from tests.conftest import ROOT


def test_compose_file_validates() -> None:
    tool = shutil.which("docker-compose")
    if tool is None:
        if os.environ.get("TACTEX_REQUIRE_COMPOSE"):
            pytest.fail("docker-compose is not installed (apt-get install docker-compose)")
        pytest.skip("docker-compose not installed")
    result = subprocess.run([tool, "-f", "compose.yaml", "config", "-q"], cwd=ROOT, capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr


def test_compose_runs_every_service_the_launcher_knows() -> None:
    compose = yaml.safe_load((ROOT / "compose.yaml").read_text())
    services = compose["services"]
    assert "router" in services
    assert set(SERVICE_MODULES) <= set(services)
    for name in SERVICE_MODULES:
        spec = services[name]
        assert spec["depends_on"]["router"]["condition"] == "service_healthy"
        assert "healthcheck" in spec
        assert "tcp/router:7447" in str(spec["environment"])
