"""Encoded inputs of a whole dataset, built once per (dataset, frames, input size) under var/cache/.

Decoding 1 MB deflate files and resizing per epoch would make CPU training data-bound; the cache is
one uint8 array (N×T×S×S×3) that training indexes directly (memory-mapped).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from services.tactile.datasets import DatasetIndex, Row, load_press
from services.tactile.datasets.dataset import CARD, INDEX, read_meta
from services.tactile.hardness.sequences import ENCODING_VERSION, encode_sequence

DEFAULT_CACHE = Path("var") / "cache" / "hardness"


@dataclass
class EncodedSet:
    """Encoded sequences (N×T×S×S×3 uint8), targets (Shore 00) and the index rows they came from."""

    x: np.ndarray
    shore00: np.ndarray
    rows: list[Row]
    dataset: dict

    def subset(self, keep: list[int] | np.ndarray) -> EncodedSet:
        keep = np.asarray(keep, dtype=np.int64)
        return EncodedSet(self.x[keep], self.shore00[keep], [self.rows[i] for i in keep], self.dataset)

    def where(self, predicate) -> EncodedSet:  # noqa: ANN001 - a Row → bool callable
        return self.subset([i for i, row in enumerate(self.rows) if predicate(row)])

    def __len__(self) -> int:
        return len(self.rows)

    def concat(self, other: EncodedSet) -> EncodedSet:
        """Both sets' presses (in memory); the dataset record stays this set's."""
        return EncodedSet(np.concatenate([np.asarray(self.x), np.asarray(other.x)]),
                          np.concatenate([self.shore00, other.shore00]), self.rows + other.rows, self.dataset)


@dataclass
class PressList:
    """The presses of a dataset folder: from index.csv, or — while generation is still running (no card
    yet) — from the metadata of the press files already written (each file is complete: written atomically)."""

    root: Path
    rows: list[Row]
    ref: dict
    listing: bytes  # what the cache key hashes

    @classmethod
    def read(cls, root: Path | str) -> PressList:
        root = Path(root)
        if (root / CARD).is_file() and (root / INDEX).is_file():
            index = DatasetIndex(root)
            card = index.card
            ref = {"name": card.get("name"), "generator_version": card.get("generator_version"),
                   "created_utc": card.get("created_utc"), "presses": len(index), "path": str(root), "partial": False}
            return cls(root, index.rows, ref, (root / INDEX).read_bytes())
        files = sorted((root / "presses").glob("*.npz"))
        if not files:
            raise FileNotFoundError(f"{root}: neither {INDEX} nor press files")
        metas = [read_meta(f) for f in files]
        rows = [Row(id=m["id"], kind=m["kind"], group=m["group"] or "", ripeness=m["ripeness"],
                    shape=m["shape"], shape_params=m["params"], shore00=float(m["shore00"]), x_mm=m["x_mm"],
                    y_mm=m["y_mm"], yaw_deg=m["yaw_deg"], split=m["split"], seed=m["seed"],
                    contact_fired=m["contact_fired"], file=m["file"]) for m in metas]
        ref = {"name": metas[0]["generator"], "generator_version": metas[0]["generator_version"], "created_utc": None,
               "presses": len(rows), "path": str(root), "partial": True}
        return cls(root, rows, ref, "\n".join(f.name for f in files).encode())


def cache_key(presses: PressList, picks: tuple[int, ...], size: int) -> str:
    text = presses.listing + json.dumps([list(picks), size, ENCODING_VERSION]).encode()
    return hashlib.sha1(text).hexdigest()[:12]


def encode_dataset(root: Path | str, picks: tuple[int, ...], size: int, cache_dir: Path | str | None = DEFAULT_CACHE,
                   progress: bool = False) -> EncodedSet:
    """All presses of the dataset at `root`, encoded; read from / written to `cache_dir` (None: no cache)."""
    presses = PressList.read(root)
    shore = np.array([r.shore00 for r in presses.rows], np.float32)
    path = None
    if cache_dir is not None:
        path = Path(cache_dir) / f"{presses.ref['name']}-{cache_key(presses, picks, size)}.npy"
        if path.is_file():
            return EncodedSet(np.load(path, mmap_mode="r"), shore, presses.rows, presses.ref)
    x = np.empty((len(presses.rows), len(picks), size, size, 3), np.uint8)
    for i, row in enumerate(presses.rows):
        reference, frames, _ = load_press(presses.root / row.file)
        x[i] = encode_sequence(reference, frames, picks, size)
        if progress and (i + 1) % 250 == 0:
            print(f"encoded {i + 1}/{len(presses.rows)}", flush=True)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        with open(tmp, "wb") as f:
            np.save(f, x)
        os.replace(tmp, path)
    return EncodedSet(x, shore, presses.rows, presses.ref)
