"""docs/results/hardness.md + .json: Table 2 (model × stage: RMSE, R², ρ), Table 3 (fruit rank tests),
per-object leave-one-out scores. Results of several models accumulate in hardness.json."""

from __future__ import annotations

import json
from pathlib import Path

from services.core import reports
from services.tactile.hardness.models import ARCHITECTURES

NAME = "hardness"
STAGES = (("pretrain", "pretrain test"), ("finetune_loo", "fine-tuned (LOO)"),
          ("finetune_loo_arm", "LOO after arm presses"), ("unseen_shapes", "unseen shapes"))
LOO_STAGES = {"finetune_loo": "", "finetune_loo_arm": " after arm presses"}


def results_path() -> Path:
    return reports.RESULTS_DIR / f"{NAME}.json"


def load_models() -> dict:
    path = results_path()
    return json.loads(path.read_text()).get("models", {}) if path.is_file() else {}


def scale_label(card: dict) -> str:
    """"paper" only at the paper's size and schedule; paper architectures below it are "reduced scale, CPU"."""
    arch, config = card["arch"], card["config"]
    if not ARCHITECTURES[arch].paper:
        return "CPU default"
    return "paper" if config["input_size"] == 224 and config["epochs"] >= 80 else "reduced scale, CPU"


def _f(value: object, digits: int = 2) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def table2(models: dict) -> list[tuple[str, ...]]:
    header = ["model", "scale"] + [f"{label} {m}" for _, label in STAGES for m in ("RMSE", "R²", "ρ")]
    rows = [tuple(header)]
    for model_id, entry in sorted(models.items()):
        if not any(key in entry.get("stages", {}) for key, _ in STAGES):
            continue  # a model scored on the rig's presses only (rig_table)
        cells = [model_id, entry.get("scale", "")]
        for key, _ in STAGES:
            stage = entry.get("stages", {}).get(key, {})
            cells += [_f(stage.get("rmse")), _f(stage.get("r2")), _f(stage.get("spearman"))]
        rows.append(tuple(cells))
    return rows


RIG_STAGES = (("arm_test", "hardness-arm test"), ("fruit_arm", "fruit-ripeness (all presses)"))


def rig_table(models: dict) -> str:
    """The model itself (not a LOO fold) on presses the simulated arm made in the rig."""
    rows = [(model_id, entry["stages"]) for model_id, entry in sorted(models.items())
            if any(k in entry.get("stages", {}) for k, _ in RIG_STAGES)]
    if not rows:
        return ""
    header = ["model"] + [f"{label} {m}" for _, label in RIG_STAGES for m in ("RMSE", "R²", "ρ", "n")]
    lines = ["### Rig arm presses", "", "| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for model_id, stages in rows:
        cells = [model_id]
        for key, _ in RIG_STAGES:
            stage = stages.get(key, {})
            cells += [_f(stage.get("rmse")), _f(stage.get("r2")), _f(stage.get("spearman")),
                      str(stage.get("n", "–"))]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join([*lines, ""])


def table3(models: dict) -> str:
    """Fruit comparisons per model: stage medians and IQR, U and (Holm-adjusted) p."""
    lines = []
    for model_id, entry in sorted(models.items()):
        kinds = entry.get("fruit", {}).get("kinds", {})
        if not kinds:
            continue
        data = entry["fruit"].get("dataset", {})
        source = f"{data.get('name')}, {data.get('presses')} presses" + (
            ", generation still running (partial)" if data.get("partial") else "")
        lines += [f"### Fruit rank test: {model_id} ({source}; {entry['fruit'].get('not_fired', 0)} presses"
                  " where the contact rule did not fire)", "",
                  "| kind | stage | n | median | 25th | 75th | comparison | U | p |", "|---" * 9 + "|"]
        for kind, result in kinds.items():
            tests = result["comparisons"]
            for i, stage in enumerate(result["stages"]):
                test = tests[i] if i < len(tests) else None
                comparison = "" if test is None else f"{test['harder']} > {test['softer']}"
                u, p = ("", "") if test is None else (f"{test['u']:.0f}", f"{test['p']:.2g}")
                lines.append(f"| {kind} | {stage['stage']} | {stage['n']} | {stage['median']:.2f} | {stage['q25']:.2f}"
                             f" | {stage['q75']:.2f} | {comparison} | {u} | {p} |")
        lines.append("")
    return "\n".join(lines)


def per_object(models: dict) -> str:
    lines = []
    for model_id, entry in sorted(models.items()):
        for key, after in LOO_STAGES.items():
            objects = entry.get("stages", {}).get(key, {}).get("per_object")
            if not objects:
                continue
            lines += [f"### Leave-one-object-out{after}: {model_id}", "",
                      "| held-out object | true | median pred | RMSE |", "|---|---|---|---|"]
            lines += [f"| {g} | {o['truth']:.0f} | {o['median']:.2f} | {o['rmse']:.2f} |" for g, o in objects.items()]
            lines.append("")
    return "\n".join(lines)


def _run_note(run: dict | None) -> str:
    """"; trained on 400 train-split presses, 3 epochs (best 3), 64 px, 2 frames, batch 16, lr 5e-04/1e-03,
    bf16, 6.9 min" (entries written before runs were recorded have none)."""
    if not run:
        return ""
    presses = "" if run.get("train_presses") is None else f" {run['train_presses']} train-split presses,"
    return (f"; trained on{presses} {run['epochs']} epochs (best {run.get('best_epoch')}), {run['input_size']} px,"
            f" {run['frames']} frames, batch {run['batch_size']}, lr {run['lr_body']:.0e}/{run['lr_head']:.0e}"
            + (", bf16" if run.get("bf16") else "") + (f", {run['train_seconds'] / 60:.1f} min"
                                                        if run.get("train_seconds") else ""))


def training_data(models: dict) -> str:
    lines = []
    for model_id, entry in sorted(models.items()):
        for stage, data in entry.get("training_data", {}).items():
            partial = " (a snapshot taken while generation was running)" if data.get("partial") else ""
            lines.append(f"- {model_id} {stage} data: {data.get('name')} {data.get('generator_version')}, "
                         f"{data.get('presses')} presses{partial}{_run_note(data.get('run'))}")
    return "\n".join(["### Training data", "", *lines, ""]) if lines else ""


def commands(models: dict) -> str:
    """Which command scored which stages of each model (rows accumulate over several commands)."""
    lines = []
    for model_id, entry in sorted(models.items()):
        by_command: dict[str, list[str]] = {}
        for key, figures in entry.get("stages", {}).items():
            by_command.setdefault(figures.get("command") or entry.get("command") or "?", []).append(key)
        lines += [f"- {model_id} {', '.join(keys)}: `{cmd}`" for cmd, keys in by_command.items()]
    return "\n".join(["### Commands", "", *lines, ""]) if lines else ""


def write(models: dict, notes: str = "") -> None:
    text = "\n".join(part for part in (training_data(models), rig_table(models), per_object(models), table3(models),
                                        commands(models), notes) if part)
    reports.save(NAME, table2(models), {"models": models}, notes=text)
