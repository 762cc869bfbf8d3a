"""Evaluation output: a readable table, and the same figures as markdown and JSON under `docs/results/`."""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

RESULTS_DIR = Path("docs") / "results"  # relative to where the command runs: the repository root


def format_table(rows: list[tuple[str, ...]]) -> str:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(widths[i]) for i, cell in enumerate(row)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def markdown_table(rows: list[tuple[str, ...]]) -> str:
    """`rows` (the first the header) as a markdown table."""
    header, body = rows[0], rows[1:]
    table = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    table += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in body]
    return "\n".join(table)


def command_line() -> str:
    """How this process was started, as a user would type it."""
    program = Path(sys.argv[0]).name
    return " ".join(["tactex", *sys.argv[1:]] if program == "tactex" else ["python", *sys.orig_argv[1:]])


def save(name: str, rows: list[tuple[str, ...]], figures: dict, notes: str = "") -> None:
    """Write `docs/results/<name>.md` (table, command, machine) and `<name>.json` (the figures)."""
    RESULTS_DIR.mkdir(parents=True, exist_ok=True)
    command = command_line()
    machine = f"{platform.machine()}, {platform.python_implementation()} {platform.python_version()}"
    text = [f"# {name}", "", f"Command: `{command}`  ", f"Run: {time.strftime('%Y-%m-%d %H:%M %Z')} on {machine}",
            "", markdown_table(rows), ""]
    if notes:
        text += [notes, ""]
    (RESULTS_DIR / f"{name}.md").write_text("\n".join(text))
    (RESULTS_DIR / f"{name}.json").write_text(json.dumps({"command": command, **figures}, indent=2) + "\n")
