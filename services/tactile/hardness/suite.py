"""One model's full evaluation (the stages whose data exist), merged into docs/results/hardness.*."""

from __future__ import annotations

import json
from pathlib import Path

from services.core import reports
from services.tactile.hardness import evaluation, report
from services.tactile.hardness.checkpoint import read_card
from services.tactile.hardness.plots import scatter
from services.tactile.hardness.runs import data_roots
from services.tactile.hardness.training import TrainConfig


def _has_data(root: Path) -> bool:
    """A finished dataset (card.json) or one still being generated (press files already written)."""
    return (Path(root) / "card.json").is_file() or any((Path(root) / "presses").glob("*.npz"))


def stage_roots_of(card: dict) -> list[Path]:
    """The dataset folders of a model's last fine-tuning run when they are not the 7 fine-tuning objects (the
    rig's arm presses): what `loo_arm` fine-tunes the pretrained checkpoint on before its folds."""
    data = card.get("data") or {}
    if card["config"]["stage"] != "finetune" or "hardness-finetune" in str(data.get("name")):
        return []
    return data_roots(data.get("path"))


def evaluate_model(model: Path, pretrained: Path, data: dict[str, Path], loo_epochs: int | None = None,
                   fired_only: bool = False, plots: bool = True, stage_roots: list[Path] | None = None) -> dict:
    """Run the requested stages ("pretrain", "loo", "loo_arm", "unseen", "fruit", "arm" → dataset folder); skipped
    stages (no data, no pretrained checkpoint, no fine-tuned model) are listed in the entry's `skipped`.

    "loo_arm" is leave-one-object-out from the pretrained checkpoint fine-tuned first on `stage_roots` (default:
    the model's own last-stage data, the rig's arm presses) by the model's own last-stage recipe.

    A pretrained-only checkpoint (card stage "pretrain") is its own pretrained checkpoint: the stages
    that use the pretrained weights (pretrain test, LOO, unseen shapes) run; the fine-tuned-model ones
    (fruit, unseen shapes after fine-tuning) are skipped."""
    card = read_card(model)
    pretrained_only = card["config"]["stage"] == "pretrain"
    pretrained = model if pretrained_only else pretrained
    models = report.load_models()
    entry = models.get(card["model_id"], {})
    command = reports_command()
    stages, skipped = entry.setdefault("stages", {}), []
    for figures in stages.values():  # stages an earlier command scored keep that command
        figures.setdefault("command", entry.get("command"))
    entry.update({"arch": card["arch"], "scale": report.scale_label(card), "config": card["config"],
                  "command": command})
    have_pretrained = (Path(pretrained) / "card.json").is_file()
    if have_pretrained:
        # runs whose checkpoint folders are gone (an earlier stage of the chain) keep what was recorded of them
        entry["training_data"] = {**entry.get("training_data", {}), "pretrain": training_run(read_card(pretrained))}
        if not pretrained_only:
            entry["training_data"].update(finetune_runs(card))
    results: dict[str, evaluation.StageResult] = {}
    roots = stage_roots or stage_roots_of(card)
    for stage, root in data.items():
        needs_pretrained = stage not in ("fruit", "arm")
        missing = (f"no dataset at {root}" if not _has_data(root)
                   else f"no pretrained checkpoint at {pretrained}" if needs_pretrained and not have_pretrained
                   else f"{model} is a pretrained-only checkpoint (Table 3 uses the fine-tuned model)"
                   if stage == "fruit" and pretrained_only else None)
        if stage == "loo_arm" and missing is None:
            missing = ("a pretrained-only checkpoint has no arm-stage recipe (loo_arm takes a fine-tuned model's)"
                       if pretrained_only else
                       "no arm presses to fine-tune on first (the model's last stage was not on them; pass"
                       " --loo-arm-data)" if not roots else
                       next((f"no dataset at {r}" for r in roots if not _has_data(r)), None))
        if missing is not None:
            skipped.append(f"{stage}: {missing}")
            continue
        if stage == "pretrain":
            results["pretrain"] = evaluation.on_split(pretrained, root, "test")
        elif stage == "loo":
            # the fine-tuned model's own recipe; a pretrained-only checkpoint gets the stage default
            rehearsal = None if pretrained_only else card["config"].get("rehearsal", 0.0)
            results["finetune_loo"] = evaluation.loo(pretrained, root, loo_epochs, rehearsal)
        elif stage == "loo_arm":
            results["finetune_loo_arm"] = evaluation.loo_after_stage(
                pretrained, roots, TrainConfig.from_dict(card["config"]), root, loo_epochs)
        elif stage == "unseen":
            results["unseen_shapes"] = evaluation.on_split(pretrained, root, None)
            if not pretrained_only:
                stages["unseen_shapes_finetuned"] = evaluation.on_split(model, root, None).figures
        elif stage == "fruit":
            entry["fruit"] = evaluation.fruit(model, root, fired_only)
            results["fruit_arm"] = evaluation.on_split(model, root, None)
        elif stage == "arm":
            # a press on a pear that tipped over touches nothing: score the presses that touched
            results["arm_test"] = evaluation.on_split(model, root, "test", fired_only=True)
    for key, result in results.items():
        stages[key] = result.figures | {"command": command}
        if plots and len(result.true) >= 2:
            path = reports.RESULTS_DIR / f"hardness_{card['model_id']}_{key}.png"
            scatter(result.pred, result.true, f"{card['model_id']}: {key} (RMSE {result.figures['rmse']:.2f})", path)
            stages[key]["plot"] = path.name
    entry["skipped"] = skipped
    models[card["model_id"]] = entry
    report.write(models, notes=NOTES)
    record_in_card(model, entry)
    return entry


def training_run(card: dict) -> dict:
    """The dataset a checkpoint was trained on plus how much of it and how long (so reduced-scale rows
    say what they were trained with)."""
    config = card["config"]
    return card["data"] | {"run": {"stage": config["stage"], "train_presses": card.get("train_presses"),
                                   "epochs": config["epochs"], "best_epoch": card.get("best_epoch"),
                                   "input_size": config["input_size"], "frames": config["frames"],
                                   "batch_size": config["batch_size"], "lr_body": config["lr_body"],
                                   "lr_head": config["lr_head"], "bf16": config["bf16"],
                                   "train_seconds": card.get("train_seconds")}}


def finetune_runs(card: dict) -> dict:
    """The fine-tuning runs behind `card`, oldest first: a model fine-tuned again (on the rig's arm
    presses) from a fine-tuned checkpoint lists that checkpoint's run too, where its folder is here."""
    runs = {}
    init = (card.get("init") or {}).get("path")
    if init and (Path(init) / "card.json").is_file():
        theirs = read_card(init)
        if theirs["config"]["stage"] == "finetune":
            runs.update(finetune_runs(theirs))
    name = card["data"].get("name")
    runs["finetune" if name in (None, "hardness-finetune") else f"finetune on {name}"] = training_run(card)
    return runs


def record_in_card(model: Path, entry: dict) -> None:
    """The model card carries its latest evaluation too (weights untouched)."""
    path = Path(model) / "card.json"
    card = json.loads(path.read_text())
    fruit = {kind: [{k: c[k] for k in ("harder", "softer", "u", "p")} for c in result["comparisons"]]
             for kind, result in entry.get("fruit", {}).get("kinds", {}).items()}
    card["evaluation"] = {"stages": entry.get("stages", {}), "fruit": fruit, "results": "docs/results/hardness.md"}
    path.write_text(json.dumps(card, indent=1) + "\n")


def reports_command() -> str:
    from services.tactile.hardness.checkpoint import command_line

    return command_line()


NOTES = """Stages: *pretrain test* = the pretrained checkpoint on the hardness-pretrain test split; *fine-tuned
(LOO)* = the pretrained checkpoint fine-tuned on 6 of the 7 fine-tuning objects and tested on the held-out
one, pooled over the 7 folds; *LOO after arm presses* = the same folds from the pretrained checkpoint fine-tuned
first on the model's own rig arm presses (its last stage's data and recipe; none of them of the 7 objects), each
fold rehearsing those presses; *unseen shapes* = the pretrained checkpoint on hardness-unseen-shapes (same
sensor setup A as pretraining). *Rig arm presses*: the model itself on presses the simulated arm made
in the rig: hardness-arm's test split (presses where the contact rule fired) and every fruit-ripeness
press (fruit at places and seeds no training press used). Fruit: one-sided Mann–Whitney U (= Wilcoxon
rank-sum) that the less ripe stage predicts harder, U of the harder stage, p Holm-adjusted within banana
and avocado. Scale "CPU default" is the shipped model; "reduced scale, CPU" marks paper architectures run
smaller than the paper (input size, epochs, data): their settings are under *Training data*, and a
pretrained-only checkpoint (no fine-tuning run) has no fruit test and LOO only where it was run.
A model trained on left-right flipped presses is read as the mean over each press and its mirror, as the
tactile service reads it (`services/tactile/hardness/README.md`); the reduced-scale rows were evaluated
before that rule (2026-12-15), one reading per press."""
