"""JSON-schema snapshots of every wire model: the checked-in contract that a test compares against."""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import BaseModel

from schemas.errors import ErrorReply
from schemas.topics import QUERIES, TOPICS

SNAPSHOT_DIR = Path(__file__).parent / "snapshots"


def wire_models() -> dict[str, type[BaseModel]]:
    """Every model that crosses the bus, by class name."""
    models: dict[str, type[BaseModel]] = {"ErrorReply": ErrorReply}
    for topic in TOPICS.values():
        models[topic.model.__name__] = topic.model
    for query in QUERIES.values():
        models[query.request.__name__] = query.request
        models[query.reply.__name__] = query.reply
    return dict(sorted(models.items()))


def render(model: type[BaseModel]) -> str:
    return json.dumps(model.model_json_schema(mode="validation"), indent=2, sort_keys=True) + "\n"


def dump(directory: Path = SNAPSHOT_DIR) -> list[Path]:
    """Write one `<Model>.json` per wire model and remove snapshots of models that no longer exist."""
    directory.mkdir(parents=True, exist_ok=True)
    models = wire_models()
    written = []
    for name, model in models.items():
        path = directory / f"{name}.json"
        path.write_text(render(model))
        written.append(path)
    for stale in directory.glob("*.json"):
        if stale.stem not in models:
            stale.unlink()
    return written


def stale_snapshots(directory: Path = SNAPSHOT_DIR) -> list[str]:
    """Names of models whose checked-in snapshot is missing, differs, or has no model any more."""
    models = wire_models()
    problems = []
    for name, model in models.items():
        path = directory / f"{name}.json"
        if not path.exists() or path.read_text() != render(model):
            problems.append(name)
    problems += [p.stem for p in directory.glob("*.json") if p.stem not in models]
    return sorted(problems)
