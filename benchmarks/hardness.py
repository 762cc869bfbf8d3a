"""Hardness inference benchmark: the shipped model on CPU, one press sequence at a time and in batches.

    python -m benchmarks.hardness [--model DIR] [--samples 16]   # writes docs/results/hardness_latency.*

Latency is one request as the tactile service answers it: a 512×512 reference and 8 press frames (the
sensor's size, the real TactEx frames), resized, differenced and run with the MC-dropout passes batched.
Batch mode runs the sequences of a whole evaluation set: sequences per second, MC passes included.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from benchmarks.timing import timed_ms
from services.core import reports as results
from services.tactile.hardness.predictor import HardnessPredictor
from services.tactile.press_folder import find_presses

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "tactex_gelsight_samples"
TARGET_MS = 50.0
BATCH = 32


def _press() -> tuple[np.ndarray, np.ndarray, str]:
    """The real banana_0 sequence when the shared data is there, else a seeded synthetic one."""
    if DATA.is_dir():
        press = find_presses(DATA)[0]
        return (*press.load(), f"real TactEx frames ({press.name}, 512x512)")
    rng = np.random.default_rng(0)
    reference = rng.integers(0, 256, (512, 512, 3), np.uint8)
    return reference, np.stack([reference] * 8), "seeded random 512x512 frames"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", type=Path, default=None, help="model folder (default: the shipped model)")
    parser.add_argument("--samples", type=int, default=16, help="MC-dropout passes per sequence")
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    predictor = HardnessPredictor.default() if args.model is None else HardnessPredictor.load(args.model)
    reference, frames, source = _press()
    latency = timed_ms(lambda: predictor.predict(reference, frames, samples=args.samples), args.repeats)
    single = timed_ms(lambda: predictor.predict(reference, frames, samples=1), args.repeats)
    references, stacks = np.stack([reference] * BATCH), np.stack([frames] * BATCH)
    batch_ms = timed_ms(lambda: predictor.predict_batch(references, stacks, samples=args.samples), 3)
    figures = {"model_id": predictor.model_id, "latency_ms": round(latency, 2), "latency_one_pass_ms": round(single, 2),
               "batch_seq_per_s": round(BATCH / (batch_ms / 1000), 1), "batch": BATCH, "mc_samples": args.samples,
               "passed": {"latency_ms": bool(latency <= TARGET_MS)}}
    rows = [("metric", "measured", "target", "result"),
            (f"latency per sequence, {args.samples} MC passes (ms)", f"{latency:.1f}", f"<= {TARGET_MS:g}",
             "PASS" if figures["passed"]["latency_ms"] else "FAIL"),
            ("latency per sequence, one pass (ms)", f"{single:.1f}", "", "info"),
            (f"batch mode, {BATCH} sequences (sequences/s)", f"{figures['batch_seq_per_s']:.1f}", "", "info")]
    print(results.format_table(rows))
    results.save("hardness_latency", rows, figures,
                 f"model {predictor.model_id}; input: {source}; torch threads as the predictor sets them")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
