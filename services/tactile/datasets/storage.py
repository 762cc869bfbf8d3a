"""On-disk format of one press: a deterministic, compressed .npz written atomically.

`np.savez_compressed` stamps each member with the current time, so two identical presses would give
different bytes; we write the zip ourselves with a fixed timestamp, so same seed → same file.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import cv2
import numpy as np

STORED_SIZE = 256  # frames are stored at 256×256 (sizes stay sane); models resize as they need
FRAMES = 8
_EPOCH = (1980, 1, 1, 0, 0, 0)


def to_stored(image: np.ndarray) -> np.ndarray:
    """An H×W×3 uint8 frame downsampled (area averaging) to the stored size."""
    if image.shape[:2] == (STORED_SIZE, STORED_SIZE):
        return np.ascontiguousarray(image, dtype=np.uint8)
    return cv2.resize(image, (STORED_SIZE, STORED_SIZE), interpolation=cv2.INTER_AREA)


def _array_bytes(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def write_press(path: Path, reference: np.ndarray, frames: list[np.ndarray], meta: dict[str, Any]) -> None:
    """Write `frames` (9×S×S×3 uint8: reference first, then the 8 press frames) and `meta` (JSON) to
    `path`, via a temporary file and a rename so an interrupted run never leaves a half file."""
    if len(frames) != FRAMES:
        raise ValueError(f"a press has {FRAMES} frames, got {len(frames)}")
    stack = np.stack([to_stored(reference), *(to_stored(f) for f in frames)])
    members = {
        "frames.npy": _array_bytes(stack),
        "meta.npy": _array_bytes(np.frombuffer(json.dumps(meta, sort_keys=True).encode(), np.uint8)),
    }
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as zf:
        for name, data in members.items():
            info = zipfile.ZipInfo(name, date_time=_EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, data)
    os.replace(tmp, path)


def load_press(path: Path | str) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """(reference S×S×3 uint8, frames 8×S×S×3 uint8, metadata dict) of one stored press."""
    with np.load(path, allow_pickle=False) as data:
        stack = data["frames"]
        meta = json.loads(data["meta"].tobytes().decode())
    if stack.ndim != 4 or stack.shape[0] != FRAMES + 1 or stack.shape[3] != 3 or stack.dtype != np.uint8:
        raise ValueError(f"{path}: expected {FRAMES + 1}×H×W×3 uint8 frames, got {stack.shape} {stack.dtype}")
    return stack[0], stack[1:], meta
