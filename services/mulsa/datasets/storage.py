"""On-disk layout of a MULSA demonstration dataset (LeRobotDataset v3 in spirit; npz + PNG instead of
parquet + mp4, because pyarrow is not installed here):

    DIR/
      meta/info.json            format, rates, stream shapes and dtypes, feature descriptions
      meta/episodes.jsonl       one line per finished episode: index, task, variant, seed, split, length, …
      data/episode_000000.npz   per-step table (action, pose, torques, scale_g, shear_mm, time_s, success,
                                truth_*) and `audio` (2 × T·4410 float32, 44.1 kHz, [gripper, base/cup])
      images/<stream>/episode_000000/frame_000000.png   table, wrist, tactile: H×W RGB PNGs, one per step
      card.json, README.md      the dataset card

An episode counts as written once its npz exists: images go first, the npz last (atomically), so an
interrupted run leaves no half episode that a resumed one would skip.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import cv2
import numpy as np

from services.mulsa.datasets.record import EpisodeRecord

STREAMS = ("table", "wrist", "tactile")
FORMAT_VERSION = "mulsa-npz-png/1"


def data_path(root: Path, stem: str) -> Path:
    return root / "data" / f"{stem}.npz"


def image_dir(root: Path, stream: str, stem: str) -> Path:
    return root / "images" / stream / stem


def is_written(root: Path, stem: str) -> bool:
    return data_path(root, stem).is_file()


def write_episode(root: Path, record: EpisodeRecord) -> None:
    stem = record.plan.stem
    for stream in STREAMS:
        final = image_dir(root, stream, stem)
        tmp = final.with_name(f".{stem}.tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        for t, frame in enumerate(record.frames[stream]):
            cv2.imwrite(str(tmp / f"frame_{t:06d}.png"), cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        shutil.rmtree(final, ignore_errors=True)
        tmp.rename(final)
    path = data_path(root, stem)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{stem}.tmp.npz")
    np.savez_compressed(tmp, audio=record.audio, **record.table)
    meta_tmp = path.with_name(f"{stem}.json")
    meta_tmp.write_text(json.dumps(record.meta) + "\n")
    os.replace(tmp, path)


def read_meta(root: Path, stem: str) -> dict:
    return json.loads((root / "data" / f"{stem}.json").read_text())


def read_table(root: Path, stem: str) -> dict[str, np.ndarray]:
    with np.load(data_path(root, stem)) as npz:
        return {k: npz[k] for k in npz.files}


def read_frames(root: Path, stream: str, stem: str) -> np.ndarray:
    files = sorted(image_dir(root, stream, stem).glob("frame_*.png"))
    if not files:
        raise FileNotFoundError(f"no {stream} frames for {stem} under {root}")
    return np.stack([cv2.cvtColor(cv2.imread(str(f), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for f in files])


def read_episodes(root: Path) -> list[dict]:
    path = Path(root) / "meta" / "episodes.jsonl"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: not a MULSA dataset, or generation did not finish")
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
