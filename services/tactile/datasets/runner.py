"""Generation: plan, skip presses already on disk, render the rest in W spawned workers, then write
index.csv and card.json. Results do not depend on W: each press is seeded from its id."""

from __future__ import annotations

import multiprocessing as mp
import platform
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from services.tactile.datasets import generators
from services.tactile.datasets.dataset import CARD, INDEX, index_text, read_meta, shore_histogram, write_atomic
from services.tactile.datasets.storage import FRAMES, STORED_SIZE, write_press


@dataclass(frozen=True)
class GenerateResult:
    out: Path
    planned: int
    written: int
    skipped: int
    seconds: float
    press_seconds: float  # mean wall time per press rendered and written in this run (0 when none)


class Progress:
    """A one-line progress bar on stderr (no tqdm in the environment)."""

    def __init__(self, total: int, label: str, stream: TextIO = sys.stderr, width: int = 30) -> None:
        self.total, self.label, self.stream, self.width = total, label, stream, width
        self.done, self.start, self._last = 0, time.perf_counter(), 0.0

    def update(self, k: int = 1) -> None:
        self.done += k
        now = time.perf_counter()
        if now - self._last < 0.2 and self.done < self.total:
            return  # redraw at most five times a second
        self._last = now
        filled = int(self.width * self.done / max(self.total, 1))
        rate = self.done / max(now - self.start, 1e-9)
        eta = (self.total - self.done) / rate if rate > 0 else 0.0
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total}"
                          f" {rate:.2f}/s eta {eta:.0f}s")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()


def _render_one(task: tuple[str, int, int, str]) -> float:
    """Plan, render and write press `index` (in a worker: only these four values cross processes)."""
    name, index, seed, out = task
    t0 = time.perf_counter()
    generator = generators.get(name)
    spec = generator.plan(index, seed)
    got = generator.render(spec)
    meta = {**generators.spec_meta(spec, generator), **got.extra}
    write_press(Path(out) / spec.file, got.reference, got.frames, meta)
    return time.perf_counter() - t0


def generate(name: str, out: Path | str, n: int | None = None, workers: int = 1, seed: int = 0,
             command: str = "", progress: bool = True) -> GenerateResult:
    generator = generators.get(name)
    out = Path(out)
    (out / "presses").mkdir(parents=True, exist_ok=True)
    for stale in (out / "presses").glob(".*.tmp"):  # left by an interrupted run
        stale.unlink()
    count = generator.default_n if n is None else n
    if count < 1:
        raise ValueError("n must be at least 1")
    specs = [generator.plan(i, seed) for i in range(count)]
    todo = [(name, s.index, seed, str(out)) for s in specs if not (out / s.file).is_file()]
    t0 = time.perf_counter()
    bar = Progress(len(todo), name) if progress and todo else None
    durations: list[float] = []
    if workers <= 1 or len(todo) <= 1:
        for task in todo:
            durations.append(_render_one(task))
            if bar:
                bar.update()
    else:
        # spawn: MuJoCo and OpenCV state must not be forked; chunks of 1 keep the bar honest
        with mp.get_context("spawn").Pool(min(workers, len(todo))) as pool:
            for seconds in pool.imap_unordered(_render_one, todo, chunksize=1):
                durations.append(seconds)
                if bar:
                    bar.update()
    elapsed = time.perf_counter() - t0
    metas = [read_meta(out / s.file) for s in specs]
    rows = [{"id": s.id, "kind": s.kind, "group": s.group, "ripeness": s.ripeness, "shape": s.shape,
             "shape_params": s.params, "shore00": s.shore00, "x_mm": s.x_mm, "y_mm": s.y_mm, "yaw_deg": s.yaw_deg,
             "split": s.split, "seed": s.seed, "contact_fired": m["contact_fired"], "file": s.file}
            for s, m in zip(specs, metas, strict=True)]
    write_atomic(out / INDEX, index_text(rows))
    press_s = sum(durations) / len(durations) if durations else 0.0
    card = build_card(generator, specs, metas, seed, count, command, workers, press_s, len(durations))
    write_atomic(out / CARD, _json(card))
    return GenerateResult(out, count, len(durations), count - len(durations), elapsed, press_s)


def _versions() -> dict[str, str]:
    import cv2
    import mujoco
    import numpy as np
    import scipy

    return {"python": platform.python_version(), "numpy": np.__version__, "opencv": cv2.__version__,
            "mujoco": mujoco.__version__, "scipy": scipy.__version__}


def build_card(generator: generators.Generator, specs: list[generators.PressSpec], metas: list[dict[str, Any]],
               seed: int, n: int, command: str, workers: int, press_s: float, timed: int) -> dict[str, Any]:
    return {
        "name": generator.name,
        "description": generator.description,
        "generator_version": generators.GENERATOR_VERSION,
        "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "command": command,
        "versions": _versions(),
        "source": generator.source,
        "sensor_setup": {"name": generator.setup, "config": generator.config().model_dump(mode="json")},
        "seeds": {"dataset": seed, "per_press": "SeedSequence([dataset seed, crc32(name), index]) → 31 bits;"
                  " it seeds the parameter draws and the simulated sensor (and the MuJoCo scene for arm presses)"},
        "counts": {
            "presses": len(specs), "requested_n": n, "default_n": generator.default_n,
            "by_split": dict(sorted(Counter(s.split for s in specs).items())),
            "by_kind": dict(sorted(Counter(s.kind for s in specs).items())),
            "by_group": dict(sorted(Counter(s.group for s in specs if s.group).items())),
            "contact_rule_not_fired": sum(not m["contact_fired"] for m in metas),
        },
        "shore00_histogram": shore_histogram([s.shore00 for s in specs]),
        "format": {"press_file": "presses/<id>.npz", "frames": f"{FRAMES + 1}×{STORED_SIZE}×{STORED_SIZE}×3 uint8 RGB,"
                   " reference first", "stored_size": STORED_SIZE, "index": INDEX},
        "timing": {"workers": workers, "presses_timed": timed, "mean_press_s": round(press_s, 3),
                   "note": "wall time per press in the last run, per worker, on the machine that ran it"},
    }


def _json(data: dict[str, Any]) -> str:
    import json

    return json.dumps(data, indent=1, ensure_ascii=False) + "\n"
