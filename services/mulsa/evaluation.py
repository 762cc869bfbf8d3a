"""Closed-loop evaluation of MULSA policies through the services (`tactex eval mulsa`).

Per model a stack runs exactly what a user runs against the rig: the task rig (the MULSA task world),
sensors, arm and the policy service. Per episode the harness resets the task rig (variant, seed), starts
the policy, follows the rig's privileged episode state and stops the policy when the task is done
(packing: peg seated; pouring: the pour finished) or the step limit passes. The harness, not the policy,
reads truth. Results: one markdown table per task shaped like the paper's, `docs/results/mulsa.json`
(per model: `success` per base, `pour_error_g` per start weight), attention-over-time plots.
"""

from __future__ import annotations

import asyncio
import json
import logging
import re
import statistics
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from schemas.mulsa import PolicyStart, PolicyStatus, PolicyStep, PolicyStop, TaskInfo, TaskReset, TaskState
from schemas.topics import (
    ARM_STATE,
    CAMERA_RGBD,
    MULSA_START,
    MULSA_STATUS,
    MULSA_STEP,
    MULSA_STOP,
    RIG_TASK_RESET,
    RIG_TASK_STATE,
)
from services.core import Node, ServiceError
from services.core import reports as results
from services.core.pubsub import Subscriber
from services.core.stack import local_stack
from services.core.waiting import within
from services.mulsa.policy.checkpoints import load_card
from services.mulsa.policy.config import PolicyConfig
from services.mulsa.policy.ensemble import load_members
from services.mulsa.policy.prior import logit_bias
from services.mulsa.settings import MulsaSettings

log = logging.getLogger(__name__)
PACKING_BASES = ("hard_slanted", "soft_slanted", "back_flat", "left_flat")
POURING_TEST_GRAMS = ("60", "110", "120")  # the paper's table: 60 g in distribution, 110 / 120 g out
CUP_SHIFT_M = (0.005, 0.010)  # test-time shift of the fixed cup (MULSA §4.2)
SEED_BASE = 100_000  # evaluation seeds, apart from the demonstrations'
STACK_SERVICES = ["task_rig", "sensors", "arm", "mulsa"]
# The task rig's Franka works farther out than the TactEx rig's box allows, and holds the cup in a side
# grasp that pours about tool −z (sim_rig/tasks/README.md).
ARM_ENV = {"TACTEX_ARM_WORKSPACE_HI": "[0.7, 0.1, 0.45]", "TACTEX_ARM_POUR_AXIS": "[0.0, 0.0, -1.0]"}
RESULTS_JSON = "mulsa.json"
ROW_NAME = re.compile(r"[A-Za-z0-9_.-]+")  # it names episodes and folders too
M = TypeVar("M")


@dataclass
class EpisodeResult:
    model: str
    task: str
    variant: str
    seed: int
    success: bool
    steps: int
    wall_s: float
    stop: str  # why it ended: done (task finished), timeout, or the policy's failure message
    pour_error_g: float | None = None
    cup_shift_m: float | None = None
    attention: list[dict[str, float]] = field(default_factory=list)  # per step: modality → share
    inference_ms: list[float] = field(default_factory=list)


def default_variants(task: str) -> tuple[str, ...]:
    return PACKING_BASES if task == "packing" else POURING_TEST_GRAMS


def cup_shift(task: str, variant: str, index: int) -> float | None:
    """Test-time shift of the fixed cup, spread over 5–10 mm by episode (packing: none)."""
    if task != "pouring":
        return None
    lo, hi = CUP_SHIFT_M
    return round(lo + (hi - lo) * ((index * 7) % 11) / 10, 4)


async def _stamped(messages: Subscriber[M], t: float) -> M:
    """The next message of subscription MESSAGES stamped T (the rig re-sends its last arm state while idle,
    so an arm state stamped T comes)."""
    while True:
        message = await messages.recv()
        if abs(message.stamp.t - t) < 1e-6:
            return message


class Harness:
    """The evaluator's side of the bus: its subscriptions live as long as the stack, because a Zenoh
    subscription declared just before a message is published may not have reached the publisher yet."""

    SETTLE_S = 0.5

    def __init__(self, node: Node, camera: str = "table", arm: str = "main") -> None:
        self.node = node
        self.frames = node.subscribe(CAMERA_RGBD, camera=camera)
        self.arm_states = node.subscribe(ARM_STATE, capacity=256, arm=arm)
        self.states = node.subscribe(RIG_TASK_STATE, capacity=4096)
        self.steps = node.subscribe(MULSA_STEP, capacity=4096)
        self.statuses = node.subscribe(MULSA_STATUS, capacity=256)

    async def settle(self) -> None:
        await asyncio.sleep(self.SETTLE_S)

    def drain(self) -> None:
        for sub in (self.frames, self.arm_states, self.states, self.steps, self.statuses):
            while sub.try_recv() is not None:
                pass

    async def reset(self, reset: TaskReset, tries: int = 3, wait_s: float = 10.0) -> TaskInfo:
        """Reset the task rig and wait until its first observation is out on the canonical camera topic
        and the arm service holds the episode's first arm state: the lockstep rig sends nothing more
        until the arm moves, so a policy started before that frame arrived would begin from the previous
        episode's last one, and a first delta step taken from the previous episode's TCP lands centimetres
        off (the rig refuses it). The frame waited for is the one stamped like the reset's step-0 task
        state: a frame of the previous episode still in flight (a loaded machine delays it past the drain)
        would otherwise pass for it, with the previous episode's arm state, re-sent while idle, to match.
        A reset is repeatable (same variant and seed, same episode), so a message lost on the way is made
        good by resetting again."""
        for _ in range(tries):
            self.drain()
            info = await self.node.call(RIG_TASK_RESET, reset)
            try:
                first = await within(self._first_state(reset), wait_s)
                await within(_stamped(self.frames, first.stamp.t), wait_s)
                await within(_stamped(self.arm_states, first.stamp.t), wait_s)
                return info
            except TimeoutError:
                continue
        raise TimeoutError(f"no camera frame and arm state after {tries} resets of the task rig")

    async def _first_state(self, reset: TaskReset) -> TaskState:
        """The task state of the reset's step 0 (the rig publishes it before the frame)."""
        while True:
            state: TaskState = await self.states.recv()
            if state.step == 0 and state.variant == reset.variant and state.seed == reset.seed:
                return state

    async def episode(self, model: str, task: str, variant: str, seed: int, max_steps: int,
                      shift_m: float | None, timeout_s: float) -> EpisodeResult:
        info = await self.reset(TaskReset(variant=variant, seed=seed, cup_shift_m=shift_m))
        episode = f"{model}-{variant}-{seed}"
        started = time.perf_counter()
        await self.node.call(MULSA_START, PolicyStart(episode=episode, task=task,
                                                      max_steps=min(max_steps, info.max_steps)))
        last: TaskState | None = None
        stop = "timeout"
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            while (state := self.states.try_recv()) is not None:
                last = state
            if last is not None and last.done:
                stop = "done"
                break
            status: PolicyStatus | None = self.statuses.try_recv()
            if status is not None and status.episode == episode and status.state in ("stopped", "failed"):
                stop = status.reason if status.reason != "error" else f"error: {status.message}"
                break
            await asyncio.sleep(0.02)
        try:
            await self.node.call(MULSA_STOP, PolicyStop(reason=stop))
        except ServiceError as exc:  # the episode's figures stand; the next start reports a stuck policy
            log.warning("mulsa.stop failed: %s", exc.message)
        wall = time.perf_counter() - started
        await asyncio.sleep(0.2)  # the last state and step messages still in flight
        while (state := self.states.try_recv()) is not None:
            last = state
        decisions: list[PolicyStep] = []
        while (step := self.steps.try_recv()) is not None:
            if step.episode == episode:
                decisions.append(step)
        success = bool(last and last.success)
        error = last.info.get("pour_error_g") if last is not None and task == "pouring" else None
        return EpisodeResult(model, task, variant, seed, success, last.step if last else 0, round(wall, 2), stop,
                             None if error is None else round(float(error), 3), shift_m,
                             [d.attention for d in decisions if d.attention is not None],
                             [round(d.inference_ms, 2) for d in decisions])


def arm_stiffness(card: dict[str, Any]) -> float:
    """The arm servo stiffness of the rig the policy's demonstrations were recorded on (dataset card's `rig`;
    datasets from before it was recorded had the stiff arm, 1)."""
    return float(((card.get("dataset_card") or {}).get("rig") or {}).get("arm_stiffness", 1.0))


def row_name(card: dict[str, Any], prior_correction: float = 0.0) -> str:
    """The table row of a policy: its model name, `-<profile>` off the CPU default, `-arm<s>` when its
    demonstrations had a softer arm, `-prior<w>` when its decisions add the training prior
    (`services.mulsa.policy.prior`)."""
    name = card["model"] if card.get("profile") == "cpu" else f"{card['model']}-{card['profile']}"
    if (stiffness := arm_stiffness(card)) != 1.0:
        name += f"-arm{stiffness:g}"
    return name if prior_correction == 0 else f"{name}-prior{prior_correction:g}"


async def evaluate_model(model_dir: Path, task: str, variants: tuple[str, ...], episodes: int, workdir: Path,
                         max_steps: int, timeout_s: float, progress: bool = True,
                         prior_correction: float = 0.0, row: str | None = None,
                         ensemble: Sequence[Path] = (), seed_base: int = SEED_BASE) -> list[EpisodeResult]:
    """ROW names the table row (default `row_name`, `-ens<n>` with ENSEMBLE members): two checkpoints of one
    model need two names. ENSEMBLE: more checkpoints deciding with MODEL_DIR (services.mulsa.policy.ensemble).
    Episode i of a variant runs seed SEED_BASE + i: another base repeats a row on fresh episodes."""
    card = load_card(model_dir)
    if card["task"] != task:
        raise ValueError(f"{model_dir} holds a {card['task']} policy, not {task}")
    name = row or row_name(card, prior_correction) + (f"-ens{1 + len(ensemble)}" if ensemble else "")
    if not ROW_NAME.fullmatch(name):
        raise ValueError(f"row name {name!r} must be letters, digits, '.', '_' or '-'")
    logit_bias(card, prior_correction)  # a card without class counts fails here, not in the stack's policy
    load_members(PolicyConfig.from_dict(card["config"]), ensemble, prior_correction)  # so does a mismatched member
    env = {**ARM_ENV, "TACTEX_TASK_RIG_TASK": task, "TACTEX_MULSA_MODEL_DIR": str(model_dir.resolve()),
           "TACTEX_MULSA_ENSEMBLE_DIRS": json.dumps([str(Path(d).resolve()) for d in ensemble]),
           "TACTEX_MULSA_PRIOR_CORRECTION": str(prior_correction),
           "TACTEX_TASK_RIG_ARM_STIFFNESS": str(arm_stiffness(card)),  # the rig the demonstrations had
           "TACTEX_SENSORS_MIC": ("gripper", "base")[card["config"].get("mic", 1)],
           "TACTEX_SENSORS_CAMERA_BACKEND": "sim", "TACTEX_SENSORS_AUDIO_BACKEND": "sim"}
    if "wrist" in card["config"].get("modalities", ()):  # the policy reads the wrist view beside the table's
        env["TACTEX_SENSORS_EXTRA_CAMERAS"] = MulsaSettings().wrist_camera
    out: list[EpisodeResult] = []
    async with local_stack(workdir / name, robot=f"eval-{task}", services=STACK_SERVICES, env=env) as stack:
        harness = Harness(stack.node)
        await harness.settle()
        for variant in variants:
            for i in range(episodes):
                result = await harness.episode(name, task, variant, seed_base + i, max_steps,
                                               cup_shift(task, variant, i), timeout_s)
                out.append(result)
                if progress:
                    extra = f", pour error {result.pour_error_g:+.2f} g" if result.pour_error_g is not None else ""
                    print(f"{name} {variant} #{i}: {'success' if result.success else 'fail'} in {result.steps} steps"
                          f" ({result.stop}, {result.wall_s:.1f} s{extra})", flush=True)
    return out


# --- reporting -------------------------------------------------------------------------------------
def summary(results_: list[EpisodeResult], task: str) -> dict[str, Any]:
    """Per variant: success rate (packing) or pour error mean ± std (pouring), with counts."""
    by_variant: dict[str, list[EpisodeResult]] = {}
    for r in results_:
        by_variant.setdefault(r.variant, []).append(r)
    out: dict[str, Any] = {"episodes": {v: len(rs) for v, rs in by_variant.items()}}
    out["success"] = {v: round(sum(r.success for r in rs) / len(rs), 3) for v, rs in by_variant.items()}
    if task == "pouring":
        errors = {v: [abs(r.pour_error_g) for r in rs if r.pour_error_g is not None] for v, rs in by_variant.items()}
        out["pour_error_g"] = {v: round(statistics.mean(e), 3) if e else None for v, e in errors.items()}
        out["pour_error_std_g"] = {v: round(statistics.pstdev(e), 3) if e else None for v, e in errors.items()}
        signed = {v: [r.pour_error_g for r in rs if r.pour_error_g is not None] for v, rs in by_variant.items()}
        out["pour_signed_error_g"] = {v: round(statistics.mean(e), 3) if e else None for v, e in signed.items()}
    ms = [m for r in results_ for m in r.inference_ms]
    out["inference_ms_median"] = round(float(np.median(ms)), 2) if ms else None
    out["wall_s_per_episode"] = round(statistics.mean(r.wall_s for r in results_), 2) if results_ else None
    shares = [a for r in results_ for a in r.attention]
    if shares:
        out["attention_mean"] = {m: round(float(np.mean([a[m] for a in shares])), 3) for m in shares[0]}
    return out


def merge_results(path: Path, task: str, model: str, figures: dict[str, Any]) -> dict[str, Any]:
    """Add one model's figures to `docs/results/mulsa.json` (other models' rows stay)."""
    data = json.loads(path.read_text()) if path.exists() else {}
    data.pop("command", None)
    data.setdefault(task, {})[model] = figures
    return data


def table_rows(task: str, models: dict[str, dict[str, Any]]) -> list[tuple[str, ...]]:
    variants = list(dict.fromkeys(v for f in models.values() for v in f["success"]))
    if task == "packing":
        rows = [("model", *variants, "episodes per base")]
        for model, f in models.items():
            rows.append((model, *(f"{f['success'].get(v, float('nan')):.2f}" for v in variants),
                         "/".join(str(f["episodes"].get(v, 0)) for v in variants)))
        return rows
    rows = [("model", *(f"{v} g: error (g)" for v in variants), "episodes per weight")]
    for model, f in models.items():
        cells = []
        for v in variants:
            mean, std = f["pour_error_g"].get(v), f["pour_error_std_g"].get(v)
            cells.append("-" if mean is None else f"{mean:.2f} ± {std:.2f}")
        rows.append((model, *cells, "/".join(str(f["episodes"].get(v, 0)) for v in variants)))
    return rows


def attention_plot(results_: list[EpisodeResult], path: Path, title: str) -> Path | None:
    """Attention share per modality over the steps of the first episode of each variant (seed Fig. 1 / 5)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    firsts = {}
    for r in results_:
        if r.attention and r.variant not in firsts:
            firsts[r.variant] = r
    if not firsts:
        return None
    fig, axes = plt.subplots(1, len(firsts), figsize=(4.2 * len(firsts), 3.2), squeeze=False, sharey=True)
    for ax, (variant, r) in zip(axes[0], firsts.items(), strict=True):
        for modality in r.attention[0]:
            ax.plot([a[modality] for a in r.attention], label=modality)
        ax.set_title(f"{variant} ({'success' if r.success else 'fail'})")
        ax.set_xlabel("control step (10 Hz)")
    axes[0][0].set_ylabel("attention share")
    axes[0][0].legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_report(task: str, model: str, results_: list[EpisodeResult], episodes_dir: Path) -> dict[str, Any]:
    """Merge this model's figures into mulsa.json, rewrite the task's table, plot its attention, keep the
    per-episode records (JSON lines) under `episodes_dir`."""
    figures = {**summary(results_, task), "command": results.command_line()}
    json_path = results.RESULTS_DIR / RESULTS_JSON
    data = merge_results(json_path, task, model, figures)
    rows = table_rows(task, data[task])
    notes = ("Closed loop through the services (task rig in lockstep, sensors, arm, mulsa policy service), "
             f"evaluation seeds {SEED_BASE}+i (another base where a row's command names `--seed-base`); "
             + ("success = peg seated within the step limit." if task == "packing"
             else "pour error = |poured − 40 g| when the pour ends; fixed cup shifted 5–10 mm.")
             + " Run one `tactex eval mulsa` per model; rows accumulate. Per-episode records: "
             f"`{episodes_dir}`.\n\nPer model:\n" + "\n".join(f"- {name}: `{f.get('command', '?')}`"
                                                  for name, f in data[task].items()))
    results.save(f"mulsa_{task}", rows, {"models": data[task]}, notes)
    json_path.write_text(json.dumps({"command": figures["command"], **data}, indent=2) + "\n")
    attention_plot(results_, results.RESULTS_DIR / f"mulsa_{task}_{model}_attention.png",
                   f"{model} on {task}: attention per modality")
    episodes_dir.mkdir(parents=True, exist_ok=True)
    with (episodes_dir / f"{task}-{model}.jsonl").open("w") as f:
        for r in results_:
            f.write(json.dumps(asdict(r)) + "\n")
    print(results.format_table(rows))
    return figures
