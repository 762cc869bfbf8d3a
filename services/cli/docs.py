"""Generated sections of markdown files: the text between `<!-- NAME:start -->` and `<!-- NAME:end -->`."""

from __future__ import annotations

from pathlib import Path


def replace_section(path: Path, name: str, text: str) -> None:
    content = path.read_text()
    start_mark, end_mark = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    if start_mark not in content or end_mark not in content:
        raise ValueError(f"{path} has no {start_mark} … {end_mark} section")
    start, end = content.index(start_mark) + len(start_mark), content.index(end_mark)
    path.write_text(content[:start] + "\n" + text + "\n" + content[end:])
