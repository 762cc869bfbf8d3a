"""The checked-in JSON-schema snapshots are the wire contract: a model change without them fails."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from schemas import snapshot


def test_snapshots_match_the_models() -> None:
    stale = snapshot.stale_snapshots()
    assert not stale, f"run `tactex schemas dump` and commit: {stale}"


def test_a_changed_model_is_detected(tmp_path: Path) -> None:
    shutil.copytree(snapshot.SNAPSHOT_DIR, tmp_path, dirs_exist_ok=True)
    path = tmp_path / "ScaleReading.json"
    schema = json.loads(path.read_text())
    schema["properties"]["grams"]["type"] = "integer"  # as if the model had changed since the snapshot
    path.write_text(json.dumps(schema))
    (tmp_path / "Removed.json").write_text("{}")
    assert snapshot.stale_snapshots(tmp_path) == ["Removed", "ScaleReading"]


def test_dump_writes_every_wire_model(tmp_path: Path) -> None:
    written = snapshot.dump(tmp_path)
    assert {p.stem for p in written} == set(snapshot.wire_models())
    assert snapshot.stale_snapshots(tmp_path) == []
    assert "ErrorReply" in snapshot.wire_models() and "RgbdFrame" in snapshot.wire_models()
