"""What a packing policy does when the peg first meets the bump, against the move the expert makes there.

    python -m benchmarks.mulsa_reactions --model-dir var/models/mulsa-packing-mulsa [--episodes 5] [--name N]
                                                                      # docs/results/mulsa_reactions[_N].md + .json

In process (task rig and policy in one loop, the policy fed by `EpisodeHistory` exactly as the
service feeds it), per base: the policy's most frequent lateral move over the 15 steps from the first
touch (peg–bump force over the expert's 0.3 N cue; −x: back off the hard slope, +x: away from the back
bump, −y: away from the left bump; "push" if it only pushes on, "no touch" if the peg never met the
bump), where the peg met the bump (its x, y off the pocket centre: the expert aligns to 0.16 mm before it
descends), the peak wrist force (the arm service aborts over its limit) and success, split by whether the
peg met the bump within 1 mm of centre along the axis it must clear the bump on (x; y for the left bump).
It tells a policy that reacts the wrong way from one that reacts late (`benchmarks.mulsa_tasks` has the
expert's force one step late). Evaluation seeds as `tactex eval mulsa` (100000 + i), on the arm the
policy's dataset card names.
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
from services.mulsa.evaluation import SEED_BASE, arm_stiffness
from services.mulsa.history import EpisodeHistory, Tick
from services.mulsa.policy.checkpoints import load_checkpoint
from services.mulsa.policy.predict import decide
from sim_rig.tasks import task_config
from sim_rig.tasks.packing import BASE_KINDS, PackingTask
from sim_rig.tasks.packing.expert import CONTACT_N
from sim_rig.tasks.packing.task import PEG_RADIUS_M

# the packing label's lateral indices (9·ix + 3·iy + iz; 1 is "stay") → the reaction it is
REACTIONS = {(0, 1): "-x", (2, 1): "+x", (1, 0): "-y", (1, 2): "+y"}
NEAR_CENTRE_MM = 1.0  # the success column splits episodes by the peg's offset along the bump's axis at the touch
EXPECTED = {"hard_slanted": "-x", "soft_slanted": "push", "back_flat": "+x", "left_flat": "-y"}


def reaction(label: int) -> str:
    ix, iy = label // 9, (label // 3) % 3
    return REACTIONS.get((ix, iy), "push" if (ix, iy) == (1, 1) else "diagonal")


def along_bump_axis(record: dict) -> float:
    """The peg's |offset| from the pocket centre at the touch (mm), along the axis it must clear the bump on."""
    return abs(record["touch_xy_mm"]["xy".index(record["bump_axis"])])


def episode(model: torch.nn.Module, kind: str, seed: int, limit_n: float, window: int = 15,
            stiffness: float = 1.0) -> dict:
    """One closed-loop episode; the policy's move is its most frequent lateral move over the `window` steps
    from the first touch ("push" when it makes none)."""
    task = PackingTask(kind, seed, task_config("packing", stiffness))
    obs = task.reset()
    history = EpisodeHistory("packing", mic=model.config.mic)
    touched_at, after_touch, peak, result, touch_xy, force = None, [], 0.0, None, None, 0.0
    for step in range(task.config.max_steps):
        history.add(Tick(table=obs.table, tactile=obs.tactile, torques=obs.torques, pose=obs.pose, wrist=obs.wrist),
                    obs.audio[model.config.mic])
        label = decide(model, history.sample()).label
        if force > CONTACT_N and touched_at is None:  # the last step met the bump: this is the reaction
            touched_at, touch_xy = step, [round(v * 1e3, 2) for v in task.peg_in_base()]
        if touched_at is not None and step - touched_at < window:
            after_touch.append(reaction(label))
        result = task.step(label)
        obs, force = result.observation, result.info["bump_force_n"]
        peak = max(peak, float(np.linalg.norm(task.rig.held_wrench()[0])))
        if result.done or peak > limit_n:
            break
    task.close()
    lateral = Counter(m for m in after_touch if m != "push")
    move = lateral.most_common(1)[0][0] if lateral else ("push" if after_touch else "no touch")
    axis = task.geometry.clear_centre(PEG_RADIUS_M)[0]  # x for the slopes and the back bump, y for the left
    return {"base": kind, "seed": seed, "start_xy_mm": [round(v * 1e3, 2) for v in task.start_offset_m],
            "touched_at": touched_at, "touch_xy_mm": touch_xy, "bump_axis": axis, "policy": move,
            "moves_after_touch": after_touch, "peak_force_n": round(peak, 1), "aborted": peak > limit_n,
            "success": bool(result and result.success and peak <= limit_n)}


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model-dir", type=Path, required=True)
    parser.add_argument("--episodes", type=int, default=5, help="per base")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--name", default="", help="suffix of the results file (mulsa_reactions_NAME)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    model, card = load_checkpoint(args.model_dir)
    if card["task"] != "packing":
        raise SystemExit(f"{args.model_dir} holds a {card['task']} policy; this reads packing policies")
    limit = ArmSettings().max_force_n
    stiffness = arm_stiffness(card)
    episodes = [episode(model, kind, SEED_BASE + i, limit, stiffness=stiffness)
                for kind in BASE_KINDS for i in range(args.episodes)]
    rows = [("base", "expert's move", "policy's move after the touch (episodes)", "right (of touched)",
             "peg off centre at the touch: mean abs x, y (mm)",
             "success: touched within 1 mm of centre along the bump's axis (x; y on left_flat) / beyond",
             "aborted over force limit", "success")]
    figures: dict = {"model": card["model"], "model_dir": str(args.model_dir), "arm_stiffness": stiffness,
                     "episodes": episodes, "per_base": {}}
    for kind in BASE_KINDS:
        eps = [e for e in episodes if e["base"] == kind]
        moves = Counter(e["policy"] for e in eps)
        touched = [e for e in eps if e["touched_at"] is not None]
        right = sum(e["policy"] == EXPECTED[kind] for e in touched) / max(len(touched), 1)
        off = np.abs([e["touch_xy_mm"] for e in touched]).mean(axis=0) if touched else np.full(2, np.nan)
        near = [e for e in touched if along_bump_axis(e) <= NEAR_CENTRE_MM]
        far = [e for e in touched if along_bump_axis(e) > NEAR_CENTRE_MM]
        by_offset = f"{sum(e['success'] for e in near)}/{len(near)}, {sum(e['success'] for e in far)}/{len(far)}"
        aborted, seated = sum(e["aborted"] for e in eps), sum(e["success"] for e in eps)
        figures["per_base"][kind] = {"policy_moves": dict(moves), "right_move": round(right, 3),
                                     "touch_offset_mm": [round(float(v), 2) for v in off],
                                     "success_touched_within_1mm_along_bump_axis": by_offset,
                                     "aborted": aborted, "success": seated, "episodes": len(eps)}
        rows.append((kind, EXPECTED[kind], ", ".join(f"{m} {n}" for m, n in moves.most_common()),
                     f"{right:.2f} ({len(touched)})", f"{off[0]:.2f}, {off[1]:.2f}", by_offset,
                     f"{aborted}/{len(eps)}", f"{seated}/{len(eps)}"))
    print(results.format_table(rows))
    results.save("mulsa_reactions" + (f"_{args.name}" if args.name else ""), rows, figures,
                 f"model {card['model']} ({args.model_dir}); in process, no services; arm servo stiffness × "
                 f"{stiffness:g}; arm force limit {limit:g} N; "
                 "the policy's move is its most frequent lateral move over the 15 steps from the first touch")
    print(json.dumps({"right_move": {k: v["right_move"] for k, v in figures["per_base"].items()},
                      "touch_offset_mm": {k: v["touch_offset_mm"] for k, v in figures["per_base"].items()},
                      "aborted": {k: v["aborted"] for k, v in figures["per_base"].items()}}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
