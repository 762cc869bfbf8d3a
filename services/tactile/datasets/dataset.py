"""A dataset folder: card.json, index.csv and presses/*.npz (see README.md), and its reader."""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from services.tactile.datasets.storage import load_press

CARD = "card.json"
INDEX = "index.csv"
INDEX_COLUMNS = ("id", "kind", "group", "ripeness", "shape", "shape_params", "shore00", "x_mm", "y_mm", "yaw_deg",
                 "split", "seed", "contact_fired", "file")
SHORE_BINS = tuple(range(0, 105, 5))


def write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def read_meta(path: Path) -> dict[str, Any]:
    """Only the metadata member of a press file (the frames are not decompressed)."""
    with np.load(path, allow_pickle=False) as data:
        return json.loads(data["meta"].tobytes().decode())


def index_text(rows: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=INDEX_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({**row, "shape_params": json.dumps(row["shape_params"], sort_keys=True),
                         "ripeness": row["ripeness"] or ""})
    return buffer.getvalue()


def shore_histogram(values: list[float]) -> dict[str, Any]:
    counts, _ = np.histogram(values, bins=SHORE_BINS)
    return {"bin_edges": list(SHORE_BINS), "counts": counts.tolist()}


@dataclass(frozen=True)
class Row:
    """One press of index.csv, typed."""

    id: str
    kind: str
    group: str
    ripeness: str | None
    shape: str
    shape_params: dict[str, Any]
    shore00: float
    x_mm: float
    y_mm: float
    yaw_deg: float
    split: str
    seed: int
    contact_fired: bool
    file: str


class DatasetIndex:
    """The presses of a dataset folder, for training code: rows, splits and loading."""

    def __init__(self, root: Path | str) -> None:
        self.root = Path(root)
        self.card: dict[str, Any] = json.loads((self.root / CARD).read_text())
        with open(self.root / INDEX, newline="") as f:
            self.rows = [Row(id=r["id"], kind=r["kind"], group=r["group"], ripeness=r["ripeness"] or None,
                             shape=r["shape"], shape_params=json.loads(r["shape_params"]), shore00=float(r["shore00"]),
                             x_mm=float(r["x_mm"]), y_mm=float(r["y_mm"]), yaw_deg=float(r["yaw_deg"]),
                             split=r["split"], seed=int(r["seed"]), contact_fired=r["contact_fired"] == "True",
                             file=r["file"]) for r in csv.DictReader(f)]

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self) -> Iterator[Row]:
        return iter(self.rows)

    def split(self, name: str) -> list[Row]:
        return [r for r in self.rows if r.split == name]

    def groups(self) -> list[str]:
        return sorted({r.group or r.kind for r in self.rows})

    def path(self, row: Row) -> Path:
        return self.root / row.file

    def load(self, row: Row | int) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        """(reference, frames, meta) of a row or a row number."""
        return load_press(self.path(self.rows[row] if isinstance(row, int) else row))

    def shore00(self, rows: list[Row] | None = None) -> np.ndarray:
        return np.array([r.shore00 for r in (self.rows if rows is None else rows)], np.float32)
