"""What a packing policy does when the peg first meets the bump, beside the expert that labelled the data.

    python -m benchmarks.mulsa_reactions --model-dir var/models/mulsa-packing-mulsa [--episodes 5]
                                                                      # docs/results/mulsa_reactions.md + .json

In process (task rig and policy in one loop, the policy fed by `EpisodeHistory` exactly as the
service feeds it), per base: the policy's most frequent lateral move over the 15 steps from the first
touch (−x: back off the hard slope, +x: away from the back bump, −y: away from the left bump; "push" if
it only pushes on, "no touch" if the peg never met the bump), the expert's move at that touch, the peak
wrist force (the arm service aborts over its limit) and success. It tells a policy that reacts the
wrong way from one that reacts late (`benchmarks.mulsa_tasks` has the expert's force one step late).
Evaluation seeds as `tactex eval mulsa` (100000 + i).
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

import numpy as np
import torch

from services.arm.settings import ArmSettings
from services.core import reports as results
from services.mulsa.evaluation import SEED_BASE
from services.mulsa.history import EpisodeHistory, Tick
from services.mulsa.policy.checkpoints import load_checkpoint
from services.mulsa.policy.predict import decide
from sim_rig.tasks.packing import BASE_KINDS, PackingExpert, PackingTask

# the packing label's lateral indices (9·ix + 3·iy + iz; 1 is "stay") → the reaction it is
REACTIONS = {(0, 1): "-x", (2, 1): "+x", (1, 0): "-y", (1, 2): "+y"}
EXPECTED = {"hard_slanted": "-x", "soft_slanted": "push", "back_flat": "+x", "left_flat": "-y"}


def reaction(label: int) -> str:
    ix, iy = label // 9, (label // 3) % 3
    return REACTIONS.get((ix, iy), "push" if (ix, iy) == (1, 1) else "diagonal")


def episode(model: torch.nn.Module, kind: str, seed: int, limit_n: float, window: int = 15) -> dict:
    """One closed-loop episode; the policy's move is its most frequent lateral move over the `window` steps
    from the first touch ("push" when it makes none)."""
    task = PackingTask(kind, seed)
    obs = task.reset()
    expert = PackingExpert(task)
    history = EpisodeHistory("packing", mic=model.config.mic)
    touched_at, expert_move, after_touch, peak, result = None, None, [], 0.0, None
    for step in range(task.config.max_steps):
        history.add(Tick(table=obs.table, tactile=obs.tactile, torques=obs.torques, pose=obs.pose, wrist=obs.wrist),
                    obs.audio[model.config.mic])
        label = decide(model, history.sample()).label
        shadow = expert.act()  # what the expert would do here (it reads the rig's truth)
        if expert.touched and touched_at is None:
            touched_at, expert_move = step, reaction(shadow)
        if touched_at is not None and step - touched_at < window:
            after_touch.append(reaction(label))
        result = task.step(label)
        obs = result.observation
        peak = max(peak, float(np.linalg.norm(task.rig.held_wrench()[0])))
        if result.done or peak > limit_n:
            break
    task.close()
    lateral = Counter(m for m in after_touch if m != "push")
    move = lateral.most_common(1)[0][0] if lateral else ("push" if after_touch else "no touch")
    return {"base": kind, "seed": seed, "touched_at": touched_at, "expert": expert_move, "policy": move,
            "moves_after_touch": after_touch, "peak_force_n": round(peak, 1), "aborted": peak > limit_n,
            "success": bool(result and result.success and peak <= limit_n)}


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model-dir", type=Path, required=True)
    parser.add_argument("--episodes", type=int, default=5, help="per base")
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    model, card = load_checkpoint(args.model_dir)
    if card["task"] != "packing":
        raise SystemExit(f"{args.model_dir} holds a {card['task']} policy; this reads packing policies")
    limit = ArmSettings().max_force_n
    episodes = [episode(model, kind, SEED_BASE + i, limit) for kind in BASE_KINDS for i in range(args.episodes)]
    rows = [("base", "expert's move", "policy's move after the touch (episodes)", "right (of touched)",
             "aborted over force limit", "success")]
    figures: dict = {"model": card["model"], "model_dir": str(args.model_dir), "episodes": episodes, "per_base": {}}
    for kind in BASE_KINDS:
        eps = [e for e in episodes if e["base"] == kind]
        moves = Counter(e["policy"] for e in eps)
        touched = [e for e in eps if e["touched_at"] is not None]
        right = sum(e["policy"] == EXPECTED[kind] for e in touched) / max(len(touched), 1)
        figures["per_base"][kind] = {"policy_moves": dict(moves), "right_move": round(right, 3),
                                     "aborted": sum(e["aborted"] for e in eps),
                                     "success": sum(e["success"] for e in eps), "episodes": len(eps)}
        rows.append((kind, EXPECTED[kind], ", ".join(f"{m} {n}" for m, n in moves.most_common()),
                     f"{right:.2f} ({len(touched)})", f"{sum(e['aborted'] for e in eps)}/{len(eps)}",
                     f"{sum(e['success'] for e in eps)}/{len(eps)}"))
    print(results.format_table(rows))
    results.save("mulsa_reactions", rows, figures,
                 f"model {card['model']} ({args.model_dir}); in process, no services; arm force limit {limit:g} N; "
                 "the policy's move is its most frequent lateral move over the 15 steps from the first touch")
    print(json.dumps({"right_move": {k: v["right_move"] for k, v in figures["per_base"].items()},
                      "aborted": {k: v["aborted"] for k, v in figures["per_base"].items()}}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
