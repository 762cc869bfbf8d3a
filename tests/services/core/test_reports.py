"""Evaluation output: the markdown table and the pair of files `save` writes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from services.core import reports


def test_markdown_table_has_a_header_rule_and_escapes_pipes() -> None:
    text = reports.markdown_table([("model", "score"), ("a|b", "0.9")])
    assert text.splitlines() == ["| model | score |", "|---|---|", "| a\\|b | 0.9 |"]


def test_save_writes_the_table_notes_and_figures(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(reports, "RESULTS_DIR", tmp_path)
    reports.save("demo", [("k", "v"), ("x", "1")], {"x": 1}, notes="two tables:\n\n| a |\n|---|")
    text = (tmp_path / "demo.md").read_text()
    assert text.startswith("# demo\n") and "| x | 1 |" in text and text.rstrip().endswith("| a |\n|---|")
    figures = json.loads((tmp_path / "demo.json").read_text())
    assert figures["x"] == 1 and "command" in figures
