"""`tactex dataset generate mulsa-packing|mulsa-pouring`: plan, skip episodes already on disk, record the
rest (in W spawned workers), then (re)build meta/episodes + meta/tasks, write meta/info.json and the card.
Results do not depend on W: each episode is seeded from the dataset seed and its index."""

from __future__ import annotations

import json
import multiprocessing as mp
import platform
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from services.mulsa.datasets.dagger import Rollout
from services.mulsa.datasets.episodes import EpisodePlan, plan
from services.mulsa.datasets.index import write_index
from services.mulsa.datasets.info import dataset_info
from services.mulsa.datasets.layout import INFO_PATH
from services.mulsa.datasets.storage import is_written, remove_partial, write_atomic, write_episode
from services.tactile.datasets.runner import Progress


@dataclass(frozen=True)
class DatasetSpec:
    name: str
    task: str  # key of sim_rig.tasks.TASKS
    description: str
    default_episodes: int
    notes: str = ""  # how the simulation departs from the real rig
    arm_stiffness: float = 1.0  # scale on the arm's servo stiffness (sim_rig.tasks.rig.SensorConfig)


DATASETS: dict[str, DatasetSpec] = {
    "mulsa-packing": DatasetSpec("mulsa-packing", "packing", "MULSA dense packing: scripted-expert episodes on the"
                                 " four bases (hard slanted, soft slanted, back flat, left flat), cycled", 100,
                                 "peg 40×60 mm PLA; pocket 48×48×35 mm, every bump leaves 2 mm; sponge is a compliant"
                                 " MuJoCo contact with the sponge acoustic material (sim_rig/tasks/packing/bases.py)"),
    "mulsa-packing-compliant": DatasetSpec(
        "mulsa-packing-compliant", "packing", "MULSA dense packing as mulsa-packing, on an arm whose joint servos"
        " are 0.3 as stiff (~6 N per mm pushed past a contact instead of ~20): a policy one step late on the"
        " hard slope stays under the arm's force limit", 100,
        "as mulsa-packing; arm servo kp × 0.3, damping ratio kept (sim_rig/tasks/rig.py, soften_servos)", 0.3),
    "mulsa-pouring": DatasetSpec("mulsa-pouring", "pouring", "MULSA pouring: scripted-expert pours of 40 g from a"
                                 " held 150 ml cup starting at 60 g or 100 g into a 250 ml cup on the scale", 40,
                                 "beads are a granular discharge model, not MuJoCo bodies; 2 mm / 10 mg beads instead"
                                 " of 1 mm porcelain (8x fewer clicks), grams and bulk density kept; bead masses are"
                                 " set on the cup bodies so scale, pad shear and torques are physical"
                                 " (sim_rig/tasks/pouring/flow.py)"),
}


@dataclass(frozen=True)
class GenerateResult:
    out: Path
    planned: int
    written: int
    skipped: int
    seconds: float
    episode_seconds: float  # mean wall time per episode recorded in this run


def get(name: str) -> DatasetSpec:
    try:
        return DATASETS[name]
    except KeyError:
        raise KeyError(f"unknown MULSA dataset {name!r}; known: {sorted(DATASETS)}") from None


def _record_one(job: tuple[dict, str, float, dict | None]) -> float:
    """Record and write one episode (in a worker: only plain values cross processes)."""
    from services.mulsa.datasets.record import record_episode
    from sim_rig.tasks import task_config

    plan_dict, out, arm_stiffness, rollout = job
    t0 = time.perf_counter()
    episode = EpisodePlan(**plan_dict)
    driven = None if rollout is None else Rollout.from_dict(rollout)
    write_episode(Path(out), record_episode(episode, task_config(episode.task, arm_stiffness), driven))
    return time.perf_counter() - t0


def generate(name: str, out: Path | str, episodes: int | None = None, workers: int = 1, seed: int = 0,
             command: str = "", progress: bool = True, rollout: Rollout | None = None) -> GenerateResult:
    """Record the episodes of dataset NAME not yet in OUT. With `rollout`, the ones recorded now are DAgger
    episodes (`dagger.py`); those already on disk keep their driver (each episode's meta names it)."""
    from sim_rig.tasks import TASKS

    spec = get(name)
    task = TASKS[spec.task]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    remove_partial(out)  # what an interrupted run left half-written
    _check_expert_version(out, task.expert.VERSION)
    count = spec.default_episodes if episodes is None else episodes
    if count < 1:
        raise ValueError("episodes must be at least 1")
    plans = plan(spec.task, task.variants, count, seed)
    driven = None if rollout is None else rollout.as_dict()
    todo = [(p.as_dict(), str(out), spec.arm_stiffness, driven) for p in plans if not is_written(out, p.index)]
    t0 = time.perf_counter()
    bar = Progress(len(todo), name) if progress and todo else None
    durations: list[float] = []
    # spawn: MuJoCo and EGL state must not be forked
    pool = mp.get_context("spawn").Pool(min(workers, len(todo))) if workers > 1 and len(todo) > 1 else None
    try:
        for seconds in pool.imap_unordered(_record_one, todo, chunksize=1) if pool else map(_record_one, todo):
            durations.append(seconds)
            if bar:
                bar.update()
    finally:
        if pool:
            pool.close()
            pool.join()
    metas = write_index(out, [p.index for p in plans])
    sensors = task.default_config().sensors
    info = dataset_info(out, metas, spec.task, sensors, task.num_actions)
    write_atomic(out / INFO_PATH, json.dumps(info, indent=1) + "\n")
    mean_s = sum(durations) / len(durations) if durations else 0.0
    card = _card(spec, metas, seed, count, command, workers, mean_s, info, len(durations), task.expert.VERSION)
    previous = out / "card.json"
    if not durations and previous.is_file():  # nothing recorded now: keep the timing of the run that did
        card["timing"] = json.loads(previous.read_text()).get("timing", card["timing"])
    write_atomic(previous, json.dumps(card, indent=1) + "\n")
    write_atomic(out / "README.md", _card_markdown(card))
    return GenerateResult(out, count, len(durations), count - len(durations), time.perf_counter() - t0, mean_s)


def _check_expert_version(out: Path, version: int) -> None:
    """A resumed run must label with the expert that labelled the episodes already on disk."""
    card = out / "card.json"
    if card.is_file():
        recorded = json.loads(card.read_text()).get("expert_version", 1)  # cards before versions: 1
        if recorded != version:
            raise ValueError(f"{out} was recorded by expert version {recorded}, this is version {version};"
                             " generate into a new folder")


def _card(spec: DatasetSpec, metas: list[dict], seed: int, count: int, command: str, workers: int,
          mean_s: float, info: dict, timed: int, expert_version: int) -> dict:
    import cv2
    import mujoco
    import numpy as np
    import pyarrow

    by_variant: dict[str, list[dict]] = {}
    expert_runs: dict[str, list[dict]] = {}  # the expert's figures: episodes it drove (not DAgger's)
    for m in metas:
        by_variant.setdefault(m["variant"], []).append(m)
        if m.get("driver", "expert") == "expert":
            expert_runs.setdefault(m["variant"], []).append(m)
    return {
        "name": spec.name,
        "description": spec.description,
        "simulation_notes": spec.notes,
        "rig": {"arm_stiffness": spec.arm_stiffness},
        "expert_version": expert_version,
        "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "command": command,
        "versions": {"python": platform.python_version(), "numpy": np.__version__, "mujoco": mujoco.__version__,
                     "opencv": cv2.__version__, "pyarrow": pyarrow.__version__},
        "seeds": {"dataset": seed, "per_episode": "SeedSequence([dataset seed, crc32(task), index]) → 31 bits"},
        "counts": {"episodes": count, "steps": sum(m["length"] for m in metas),
                   "by_split": dict(sorted(Counter(m["split"] for m in metas).items())),
                   "by_variant": {k: len(v) for k, v in sorted(by_variant.items())}},
        "drivers": _drivers(metas),
        "expert": {k: {"success_rate": round(sum(m["success"] for m in v) / len(v), 3),
                       "mean_length": round(sum(m["length"] for m in v) / len(v), 1),
                       **({"mean_pour_error_g": round(sum(abs(m["pour_error_g"]) for m in v) / len(v), 3)}
                          if "pour_error_g" in v[0] else {})}
                   for k, v in sorted(expert_runs.items())},
        "format": info,
        "timing": {"workers": workers, "episodes_timed": timed, "mean_episode_s": round(mean_s, 2),
                   "note": "wall time per episode in the last run, per worker, on the machine that ran it"},
    }


def _driver_name(meta: dict) -> str:
    """'policy NAME beta B', plus ' prior W' where the policy decided with a prior correction."""
    prior = meta.get("prior_correction") or 0.0  # absent (None) in episodes recorded before it existed
    return f"policy {meta['policy']} beta {meta['beta']:g}" + (f" prior {prior:g}" if prior else "")


def _drivers(metas: list[dict]) -> dict:
    """Who drove the episodes: the expert, or a policy (DAgger, `dagger.py`) with its success and steps."""
    out: dict[str, dict] = {}
    for m in metas:
        key = "expert" if m.get("driver", "expert") == "expert" else _driver_name(m)
        entry = out.setdefault(key, {"episodes": 0, "successes": 0})
        entry["episodes"] += 1
        entry["successes"] += bool(m["success"])
        if key != "expert":
            entry.update(policy_sha256=m["policy_sha256"])
            entry["policy_steps"] = entry.get("policy_steps", 0) + m["policy_steps"]
    return out


def _card_markdown(card: dict) -> str:
    lines = [f"# {card['name']}", "", card["description"], "", f"Simulation: {card['simulation_notes']}", "",
             f"Command: `{card['command']}`", "", f"Expert version: {card['expert_version']}", "",
             "| variant | episodes | expert success | mean length |", "| --- | --- | --- | --- |"]
    for variant, stats in card["expert"].items():
        lines.append(f"| {variant} | {card['counts']['by_variant'][variant]} | {stats['success_rate']} |"
                     f" {stats['mean_length']} |")
    if set(card["drivers"]) != {"expert"}:
        lines += ["", "Drivers (DAgger: a policy drove, the expert labelled; `services/mulsa/datasets/dagger.py`):", ""]
        lines += [f"- {who}: {d['episodes']} episodes, {d['successes']} succeeded"
                  for who, d in card["drivers"].items()]
    lines += ["", "Layout: LeRobotDataset v3 (`meta/info.json`): one parquet table per episode under `data/`,"
              " PNG frames under `images/`, 44.1 kHz audio as npy under `audio/`, episode and task tables under"
              " `meta/`. Read with `services.mulsa.datasets.iter_samples`; details in"
              " services/mulsa/datasets/README.md.", ""]
    return "\n".join(lines)
