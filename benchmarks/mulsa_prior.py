"""How much of the training prior a MULSA policy should add back when it decides (`policy/prior.py`).

    python -m benchmarks.mulsa_prior --model-dir var/models/mulsa-pouring-mulsa [--weights 0,0.5,1,1.5]
                                     [--episodes 5] [--name N]  # docs/results/mulsa_prior_<task>[_N].md + .json

In process (task and policy in one loop, the policy fed by `EpisodeHistory` as the service feeds it), on
the demonstrations' conditions (pouring: the 60 / 100 g starts, fixed cup in place; packing: the four
bases) and on seeds 200000+i, apart from both the demonstrations' and `tactex eval mulsa`'s (100000+i).
So the weight is chosen on conditions the evaluation does not score. Per weight and variant: pouring,
the signed and absolute pour error and success (|error| ≤ 1 g); packing, success (peg seated and the
wrist force under the arm service's abort limit).
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path
from typing import Any

import numpy as np
import torch

from services.arm.settings import ArmSettings
from services.core import reports as results
from services.mulsa.evaluation import arm_stiffness
from services.mulsa.history import EpisodeHistory, Tick
from services.mulsa.policy.checkpoints import load_checkpoint
from services.mulsa.policy.model import MulsaPolicy
from services.mulsa.policy.predict import decide
from services.mulsa.policy.prior import logit_bias
from sim_rig.tasks import TASKS, task_config

SEED_BASE = 200_000


def episode(model: MulsaPolicy, bias: torch.Tensor | None, variant: str, seed: int, limit_n: float,
            arm_stiffness: float = 1.0) -> dict[str, Any]:
    """One closed-loop episode in process, on the arm the policy's demonstrations had; packing fails when
    the held peg's wrench passes LIMIT_N."""
    task_name = model.config.task
    task = TASKS[task_name].make(variant, seed, task_config(task_name, arm_stiffness))
    obs = task.reset()
    history = EpisodeHistory(task_name, mic=model.config.mic)
    result, aborted, steps = None, False, 0
    try:
        while steps < task.config.max_steps:
            steps += 1
            history.add(Tick(table=obs.table, tactile=obs.tactile, torques=obs.torques, pose=obs.pose,
                             wrist=obs.wrist), obs.audio[model.config.mic])
            result = task.step(decide(model, history.sample(), bias).label)
            obs = result.observation
            aborted = task_name == "packing" and float(np.linalg.norm(task.rig.held_wrench()[0])) > limit_n
            if result.done or aborted:
                break
        out: dict[str, Any] = {"variant": variant, "seed": seed, "steps": steps,
                               "success": bool(result and result.success and not aborted)}
        if task_name == "pouring":
            out["pour_error_g"] = round(float(task.summary()["pour_error_g"]), 3)
        return out
    finally:
        task.close()


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model-dir", type=Path, required=True)
    parser.add_argument("--weights", default="0,0.5,1,1.5", help="prior-correction weights, comma separated")
    parser.add_argument("--episodes", type=int, default=5, help="per variant and weight")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--name", default="", help="results file mulsa_prior_<task>_<name> (default: _<task>)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    model, card = load_checkpoint(args.model_dir)
    task = card["task"]
    variants = TASKS[task].variants
    limit = ArmSettings().max_force_n
    weights = [float(w) for w in args.weights.split(",")]
    runs: dict[str, list[dict[str, Any]]] = {}
    for weight in weights:
        bias = logit_bias(card, weight)
        runs[f"{weight:g}"] = [episode(model, bias, v, SEED_BASE + i, limit, arm_stiffness(card))
                               for v in variants for i in range(args.episodes)]
        print(f"weight {weight:g}: {runs[f'{weight:g}']}", flush=True)
    figures: dict[str, Any] = {"model": card["model"], "task": task, "model_dir": str(args.model_dir),
                               "arm_stiffness": arm_stiffness(card),
                               "episodes_per_variant": args.episodes, "per_weight": {}}
    if task == "pouring":
        rows = [("prior weight", *(f"{v} g: signed / abs error (g)" for v in variants), "success (|error| ≤ 1 g)")]
    else:
        rows = [("prior weight", *variants, "success")]
    for weight, eps in runs.items():
        per: dict[str, Any] = {"success": round(sum(e["success"] for e in eps) / len(eps), 3)}
        cells = []
        for v in variants:
            vs = [e for e in eps if e["variant"] == v]
            if task == "pouring":
                errors = [e["pour_error_g"] for e in vs]
                per[v] = {"signed_error_g": round(statistics.mean(errors), 3),
                          "abs_error_g": round(statistics.mean(abs(e) for e in errors), 3)}
                cells.append(f"{per[v]['signed_error_g']:+.2f} / {per[v]['abs_error_g']:.2f}")
            else:
                per[v] = {"success": round(sum(e["success"] for e in vs) / len(vs), 3)}
                cells.append(f"{per[v]['success']:.2f}")
        figures["per_weight"][weight] = {**per, "episodes": eps}
        rows.append((weight, *cells, f"{per['success']:.2f}"))
    print(results.format_table(rows))
    results.save(f"mulsa_prior_{task}" + (f"_{args.name}" if args.name else ""), rows, figures,
                 f"model {card['model']} on {task} ({args.model_dir}); in process, no services; demonstration "
                 f"conditions, seeds {SEED_BASE}+i; {args.episodes} episodes per variant and weight")
    print(json.dumps({"task": task, **{w: {k: v for k, v in f.items() if k != "episodes"}
                                       for w, f in figures["per_weight"].items()}}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
