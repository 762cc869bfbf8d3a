"""The README's topic table is the registry's (regenerate with `tactex topics`)."""

from __future__ import annotations

from services.cli.bus_commands import topic_table
from tests.conftest import ROOT


def test_readme_lists_every_topic_and_query() -> None:
    assert topic_table() in (ROOT / "README.md").read_text()


def test_readme_shows_the_example_service_as_it_is() -> None:
    code = (ROOT / "services" / "safety" / "service.py").read_text()
    assert code[code.index("import time"):] in (ROOT / "README.md").read_text()


def test_rig_readme_lists_the_catalogue() -> None:
    from sim_rig.objects.catalogue import markdown_table

    assert markdown_table() in (ROOT / "sim_rig" / "README.md").read_text()
