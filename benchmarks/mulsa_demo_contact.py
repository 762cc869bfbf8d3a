"""How much of a packing expert's reaction to the bump happens while the peg touches it.

    python -m benchmarks.mulsa_demo_contact --data var/datasets/mulsa-packing-compliant [--data DIR ...]
                                                         # docs/results/mulsa_demo_contact.md + .json

Per dataset and base, over its episodes: the steps whose peg–bump force is over the expert's 0.3 N cue,
the reaction steps from the first touch on (the base's lateral move: −x hard slope, +x back bump, −y
left bump) and the share of those decided on a step with no contact. A reaction decided in free air can
only come from what the policy remembers, and its history holds one frame every 0.5 s. The soft slope
has no reaction (push on). Reads the stored `truth_bump_force_n`, never a policy input.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from services.core import reports as results
from services.mulsa.actions import packing_label
from services.mulsa.datasets.index import read_episodes
from services.mulsa.datasets.storage import read_table
from sim_rig.tasks.packing.expert import CONTACT_N

REACTION = {"hard_slanted": packing_label(0, 1, 1), "back_flat": packing_label(2, 1, 1),
            "left_flat": packing_label(1, 0, 1)}


def per_base(root: Path) -> dict[str, dict]:
    counts: dict[str, dict[str, list[int]]] = {}
    for meta in read_episodes(root):
        if meta["variant"] not in REACTION:
            continue
        table = read_table(root, meta["index"])
        force = np.asarray(table["truth_bump_force_n"], np.float32).ravel()  # the state step t was decided on
        touched = np.maximum.accumulate(force > CONTACT_N)  # from the first touch on (aligning moves +x too)
        reacts = (np.asarray(table["action"]).ravel() == REACTION[meta["variant"]]) & touched
        c = counts.setdefault(meta["variant"], {"contact": [], "reaction": [], "free": []})
        c["contact"].append(int((force > CONTACT_N).sum()))
        c["reaction"].append(int(reacts.sum()))
        c["free"].append(int((reacts & (force <= CONTACT_N)).sum()))
    return {kind: {"episodes": len(c["contact"]), "contact_steps_median": float(np.median(c["contact"])),
                   "contact_steps_range": [min(c["contact"]), max(c["contact"])],
                   "reaction_steps_median": float(np.median(c["reaction"])),
                   "reaction_in_free_air": round(sum(c["free"]) / max(sum(c["reaction"]), 1), 3)}
            for kind, c in counts.items()}


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--data", type=Path, action="append", required=True, help="dataset folder; repeat")
    args = parser.parse_args()
    rows = [("dataset", "expert version", "base", "episodes", "contact steps: median (range)",
             "reaction steps: median", "reaction decided in free air")]
    figures: dict = {}
    for root in args.data:
        card = json.loads((root / "card.json").read_text())
        version = card.get("expert_version", 1)
        stats = per_base(root)
        figures[root.name] = {"expert_version": version, "per_base": stats}
        for kind, s in stats.items():
            lo, hi = s["contact_steps_range"]
            rows.append((root.name, str(version), kind, str(s["episodes"]),
                         f"{s['contact_steps_median']:g} ({lo}–{hi})", f"{s['reaction_steps_median']:g}",
                         f"{s['reaction_in_free_air']:.2f}"))
    print(results.format_table(rows))
    results.save("mulsa_demo_contact", rows, figures,
                 f"contact: peg–bump force over {CONTACT_N:g} N on the step the label was decided on"
                 " (privileged truth)")
    print(json.dumps({name: {k: v["reaction_in_free_air"] for k, v in f["per_base"].items()}
                      for name, f in figures.items()}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
