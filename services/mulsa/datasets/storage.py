"""Writing and reading one episode of a MULSA demonstration dataset (paths in layout.py):

    data/chunk-000/episode-000000.parquet    one row per control step (columns.py); the episode's meta
                                             (variant, seed, split, success, …) in the file's metadata
    audio/chunk-000/episode-000000.npy       float32 (2, T·4410) at 44.1 kHz, [gripper, base/cup]
    images/observation.images.<stream>/episode-000000/frame-000000.png   H×W RGB, one per step

An episode counts as written once its parquet file exists: images and audio go first, the parquet file
last (each atomically), so an interrupted run leaves no half episode that a resumed one would skip.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import cv2
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from services.mulsa.datasets.columns import episode_table, recorded_arrays
from services.mulsa.datasets.layout import STREAMS, audio_path, data_path, frame_name, image_dir
from services.mulsa.datasets.record import EpisodeRecord

META_KEY = b"tactex.episode"  # parquet key-value metadata: the episode's meta line as JSON
TMP = ".tmp"


def is_written(root: Path, episode: int) -> bool:
    return data_path(root, episode).is_file()


def write_episode(root: Path, record: EpisodeRecord) -> None:
    episode = record.plan.index
    for stream in STREAMS:
        final = image_dir(root, stream, episode)
        tmp = final.with_name(f".{final.name}{TMP}")
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        for t, frame in enumerate(record.frames[stream]):
            cv2.imwrite(str(tmp / frame_name(t)), cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        shutil.rmtree(final, ignore_errors=True)
        tmp.rename(final)
    audio = audio_path(root, episode)
    _replace_with(audio, lambda f: np.save(f, np.asarray(record.audio, np.float32)))
    write_table(data_path(root, episode), episode_table(episode, record.table), record.meta)


def write_table(path: Path, table: pa.Table, meta: dict | None = None) -> None:
    if meta is not None:
        table = table.replace_schema_metadata({**(table.schema.metadata or {}), META_KEY: json.dumps(meta).encode()})
    _replace_with(path, lambda f: pq.write_table(table, f, compression="zstd"))


def read_meta(root: Path, episode: int) -> dict:
    return json.loads(pq.read_schema(data_path(root, episode)).metadata[META_KEY])


def read_episode_table(root: Path, episode: int) -> pa.Table:
    path = data_path(root, episode)
    if not path.is_file():
        raise FileNotFoundError(f"episode {episode} is not written under {root} ({path} is missing)")
    return pq.read_table(path)


def read_table(root: Path, episode: int) -> dict[str, np.ndarray]:
    """The recorded per-step arrays (EpisodeRecord.table keys) plus `audio`, as they were written."""
    table = recorded_arrays(read_episode_table(root, episode))
    table["audio"] = np.load(audio_path(root, episode))
    return table


def read_frames(root: Path, stream: str, episode: int) -> np.ndarray:
    files = sorted(image_dir(root, stream, episode).glob("frame-*.png"))
    if not files:
        raise FileNotFoundError(f"no {stream} frames for episode {episode} under {root}")
    return np.stack([cv2.cvtColor(cv2.imread(str(f), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for f in files])


def remove_partial(root: Path) -> None:
    """Drop what an interrupted run left half-written (temporary files and image folders)."""
    for sub in ("data", "audio", "images", "meta"):
        for tmp in list((root / sub).rglob(f".*{TMP}")):
            shutil.rmtree(tmp) if tmp.is_dir() else tmp.unlink()


def write_atomic(path: Path, text: str) -> None:
    _replace_with(path, lambda f: f.write(text.encode()))


def _replace_with(path: Path, write) -> None:
    """Write PATH through a temporary sibling and rename it into place (readers never see half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}{TMP}")
    with open(tmp, "wb") as f:
        write(f)
    os.replace(tmp, path)
