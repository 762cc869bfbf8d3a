"""MULSA policy cost on this CPU: per-step inference (preprocessing a contract sample + the model, batch 1)
and parameters for the paper configuration and the CPU default, plus CPU-default training throughput.

    python -m benchmarks.mulsa_policy            # writes docs/results/mulsa_policy.md and .json
    python -m benchmarks.mulsa_policy --quick    # fewer repeats, no file written

Inputs are random arrays of the sample contract's shapes at the dataset's native 96×128; weights are
random (cost does not depend on them). 2 threads, as on the target machine. The closed loop runs at
10 Hz, so a step must fit in 100 ms; the CPU default's target is 50 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from collections.abc import Callable

import numpy as np
import torch

from services.core import reports as results
from services.mulsa.policy.inputs import observation
from services.mulsa.policy.model import count_parameters
from services.mulsa.policy.registry import build_policy, make_config

TARGET_CPU_STEP_MS = 50.0
CASES = [("mulsa", "paper"), ("mulsa", "cpu"), ("concat", "cpu"), ("lstm", "cpu"), ("v_ft", "cpu")]


def contract_sample(rng: np.random.Generator, task: str = "packing", h: int = 96, w: int = 128) -> dict:
    frames = {k: rng.integers(0, 256, (6, h, w, 3), dtype=np.uint8) for k in ("table", "wrist", "tactile")}
    return {"task": task, "episode": 0, "step": 30, **frames, "tactile_first": frames["tactile"][0],
            "audio": (0.1 * rng.standard_normal((2, 48000))).astype(np.float32),
            "torques": rng.standard_normal((6, 7)).astype(np.float32),
            "pose": np.zeros(6, np.float32), "action": 13}


def median_ms(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall and process-CPU milliseconds per call (CPU time counts all threads; on a shared,
    oversubscribed machine it shows the work itself while wall time also shows the waiting)."""
    fn()  # warm-up (first-call allocations, oneDNN kernel selection)
    wall, cpu = [], []
    for _ in range(repeats):
        started, started_cpu = time.perf_counter(), time.process_time()
        fn()
        wall.append((time.perf_counter() - started) * 1000)
        cpu.append((time.process_time() - started_cpu) * 1000)
    return statistics.median(wall), statistics.median(cpu)


def train_samples_per_s(model_name: str, profile: str, sample: dict, batch: int, steps: int) -> float:
    config = make_config(model_name, "packing", profile)
    model = build_policy(config).train()
    obs = observation(sample, config)
    inputs = {k: v.expand(batch, *v.shape[1:]).contiguous() for k, v in obs.items()}
    labels = torch.zeros(batch, dtype=torch.long)
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-4)

    def step() -> None:
        loss = torch.nn.functional.cross_entropy(model(inputs).logits, labels)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()

    return batch / (median_ms(step, steps)[0] / 1000)


def measure(threads: int, sample: dict, repeats: int) -> dict[str, dict]:
    torch.set_num_threads(threads)
    out: dict[str, dict] = {"step_ms": {}, "step_cpu_ms": {}, "model_ms": {}, "params": {}}
    for name, profile in CASES:
        key = f"{name}/{profile}"
        config = make_config(name, "packing", profile)
        model = build_policy(config).eval()
        obs = observation(sample, config)
        n = repeats if profile == "cpu" else 3
        with torch.no_grad():
            out["model_ms"][key] = round(median_ms(lambda m=model, o=obs: m(o), n)[0], 2)
            wall, cpu = median_ms(lambda m=model, c=config: m(observation(sample, c)), n)
        out["step_ms"][key], out["step_cpu_ms"][key] = round(wall, 2), round(cpu, 2)
        out["params"][key] = count_parameters(model)
    out["train_samples_per_s"] = {"mulsa/cpu": round(train_samples_per_s("mulsa", "cpu", sample, 32, 3), 1)}
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, no docs/results file")
    args = parser.parse_args()
    sample = contract_sample(np.random.default_rng(0))
    repeats = 3 if args.quick else 15
    one, two = measure(1, sample, repeats), measure(2, sample, repeats)
    load = round(os.getloadavg()[0], 1)
    # On an idle machine a 1-thread step's wall time is its CPU time; on this shared, oversubscribed one
    # the CPU time is the figure that does not depend on what else runs, so the target is checked on it.
    figures = {"step_ms": one["step_ms"], "step_cpu_ms": one["step_cpu_ms"], "step_ms_2_threads": two["step_ms"],
               "model_ms_2_threads": two["model_ms"], "params": two["params"],
               "train_samples_per_s": {"2_threads": two["train_samples_per_s"]["mulsa/cpu"],
                                       "1_thread": one["train_samples_per_s"]["mulsa/cpu"]},
               "load_average_1min": load,
               "passed": {"cpu_step_cpu_ms": bool(one["step_cpu_ms"]["mulsa/cpu"] <= TARGET_CPU_STEP_MS)}}
    rows = [("model/profile", "CPU ms per step, 1 thread", "step ms, 1 thread", "step ms, 2 threads", "params")]
    rows += [(k, f"{one['step_cpu_ms'][k]:.1f}", f"{one['step_ms'][k]:.1f}", f"{two['step_ms'][k]:.1f}",
              f"{two['params'][k] / 1e6:.2f} M") for k in two["step_ms"]]
    rate = figures["train_samples_per_s"]
    notes = (f"step = preprocessing one contract sample (96×128 frames, 3 s of audio) + the model, batch 1; median "
             f"of {repeats} (paper: 3). mulsa/cpu training at batch 32: {rate['2_threads']} samples/s with 2 threads, "
             f"{rate['1_thread']} with 1. 1-min load average at the end: {load} — a shared machine; an oversubscribed "
             "CPU makes 2-thread OpenMP runs wait on each other, so the CPU-time column is the one to compare; the "
             f"CPU-default target ({TARGET_CPU_STEP_MS:g} ms) is checked on it.")
    print(results.format_table(rows))
    print(notes)
    if not args.quick:
        results.save("mulsa_policy", rows, figures, notes)
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
