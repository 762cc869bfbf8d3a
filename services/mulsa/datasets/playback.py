"""Episode playback for `tactex rig view --episode DIR`: a strip of PNGs per stream (every `every`-th
step, labelled with step and action) and a spectrogram per microphone."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from services.mulsa.datasets.index import read_episodes
from services.mulsa.datasets.info import MICROPHONES
from services.mulsa.datasets.layout import RECORD_RATE, STREAMS
from services.mulsa.datasets.storage import read_frames, read_table
from sim_rig.view import spectrogram_image


def _tile(frame: np.ndarray, label: str, size: tuple[int, int] = (256, 192)) -> np.ndarray:
    tile = cv2.cvtColor(cv2.resize(frame, size, interpolation=cv2.INTER_NEAREST), cv2.COLOR_RGB2BGR)
    cv2.putText(tile, label, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return tile


def write_episode_views(root: Path | str, episode: int, out: Path | str, tiles: int = 8) -> list[Path]:
    root, out = Path(root), Path(out)
    metas = {m["index"]: m for m in read_episodes(root)}
    if episode not in metas:
        raise KeyError(f"episode {episode} is not in {root} (has {sorted(metas)[:5]}…)")
    stem = f"episode_{episode:06d}"
    table = read_table(root, episode)
    out.mkdir(parents=True, exist_ok=True)
    steps = np.unique(np.linspace(0, len(table["action"]) - 1, tiles).astype(int))
    written = []
    for stream in STREAMS:
        frames = read_frames(root, stream, episode)
        strip = np.hstack([_tile(frames[t], f"t={t} a={int(table['action'][t])}") for t in steps])
        path = out / f"{stem}_{stream}.png"
        cv2.imwrite(str(path), strip)
        written.append(path)
    for channel, mic in enumerate(MICROPHONES):
        path = out / f"{stem}_audio_{mic}.png"
        cv2.imwrite(str(path), spectrogram_image(table["audio"][channel], RECORD_RATE))
        written.append(path)
    return written
