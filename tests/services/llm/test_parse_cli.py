"""`tactex parse TEXT`: the plan as JSON; unknown objects and non-requests exit 1 with the reason."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from services.cli.main import app

RUNNER = CliRunner()


def test_parse_prints_the_plan() -> None:
    result = RUNNER.invoke(app, ["parse", "which of the two kiwis is softer?"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == {"property": "softness", "intent": "superlative",
                                         "objects": [{"kind": "kiwi", "count": 2}], "superlative": "most",
                                         "comparative": True}


def test_not_a_request_exits_non_zero_with_the_help_text() -> None:
    result = RUNNER.invoke(app, ["parse", "hello"])
    assert result.exit_code == 1
    assert "which banana is ripest?" in result.stderr and "I know:" in result.stderr
    assert result.stdout == ""


def test_unknown_objects_exit_non_zero_naming_them() -> None:
    result = RUNNER.invoke(app, ["parse", "how ripe is the durian?"])
    assert result.exit_code == 1 and "I don't know 'durian'" in result.stderr
