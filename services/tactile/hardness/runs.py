"""Training runs: pretraining on a pretraining set, fine-tuning from a checkpoint, leave-one-object-out."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch

from services.tactile.hardness.cache import DEFAULT_CACHE, EncodedSet, encode_dataset
from services.tactile.hardness.checkpoint import CheckpointError, command_line, load_checkpoint, save_checkpoint
from services.tactile.hardness.metrics import scores
from services.tactile.hardness.models import ARCHITECTURES, HardnessNet, build_model
from services.tactile.hardness.sequences import picks_for
from services.tactile.hardness.training import TrainConfig, TrainResult, predict, train

# Stage defaults: the paper's (TactEx appendix A, Table 7) and the CPU default's (from scratch, so higher lrs)
PAPER_DEFAULTS = {"pretrain": {"epochs": 80, "input_size": 224, "batch_size": 8, "lr_body": 3e-5, "lr_head": 5e-5},
                  "finetune": {"epochs": 15, "input_size": 224, "batch_size": 8, "lr_body": 3e-5, "lr_head": 5e-5}}
CPU_DEFAULTS = {"pretrain": {"epochs": 10, "input_size": 64, "batch_size": 16, "lr_body": 5e-4, "lr_head": 1e-3},
                "finetune": {"epochs": 4, "input_size": 64, "batch_size": 16, "lr_body": 1e-4, "lr_head": 2e-4,
                             "rehearsal": 2.0}}  # measured: LOO RMSE 6.36 against 7.44 without, fruit 9.0 / 11.1


def default_config(arch: str, stage: str, **overrides: object) -> TrainConfig:
    """The stage's defaults for `arch`, with the given (non-None) overrides."""
    table = PAPER_DEFAULTS if ARCHITECTURES[arch].paper else CPU_DEFAULTS
    values = {**table[stage], **{k: v for k, v in overrides.items() if v is not None}}
    return TrainConfig(arch=arch, stage=stage, **values)  # type: ignore[arg-type]


def model_id(config: TrainConfig) -> str:
    return f"{config.arch}-{config.input_size}-f{config.frames}"


def encoded(root: Path | str, config: TrainConfig, cache_dir: Path | str | None = DEFAULT_CACHE) -> EncodedSet:
    return encode_dataset(root, picks_for(config.frames), config.input_size, cache_dir)


def encoded_all(roots: Sequence[Path | str], config: TrainConfig) -> EncodedSet:
    """Several datasets as one; its record names them all (`parts` keeps each one's own record)."""
    sets = [encoded(root, config) for root in roots]
    if len(sets) == 1:
        return sets[0]
    whole = functools.reduce(EncodedSet.concat, sets)
    parts = [s.dataset for s in sets]
    record = {"name": " + ".join(str(p.get("name")) for p in parts), "presses": sum(p.get("presses", 0) for p in parts),
              "generator_version": " + ".join(sorted({str(p.get("generator_version")) for p in parts})),
              "path": ",".join(str(p.get("path")) for p in parts), "partial": any(p.get("partial") for p in parts),
              "parts": parts}
    return EncodedSet(whole.x, whole.shore00, whole.rows, record)


@dataclass
class RunOutput:
    model: HardnessNet
    result: TrainResult
    metrics: dict


def initial_model(config: TrainConfig, init: Path | str | None, backbone_weights: Path | str | None,
                  ) -> tuple[HardnessNet, dict | None]:
    """A fresh model (seeded) or the weights of `init`, whose architecture and input must match."""
    torch.manual_seed(config.seed)
    if init is None:
        return build_model(config.arch, backbone_weights), None
    model, card = load_checkpoint(init)
    theirs = card["config"]
    if (card["arch"], theirs["input_size"], theirs["frames"]) != (config.arch, config.input_size, config.frames):
        raise CheckpointError(f"{init} is {card['arch']} at {theirs['input_size']} px with {theirs['frames']} frames;"
                              f" this run is {config.arch} at {config.input_size} px with {config.frames}")
    return model, card


def card_for(config: TrainConfig, output: RunOutput, data: EncodedSet, init_card: dict | None,
             init: Path | str | None, **extra: object) -> dict:
    return {"arch": config.arch, "architecture": vars(ARCHITECTURES[config.arch]) | {"paper": ARCHITECTURES[
                config.arch].paper},
            "picks": list(picks_for(config.frames)), "input": "128 + (Ck − C1) per picked frame, area-resized,"
            " /255, ImageNet normalisation", "target": "Shore 00 / 100 (loss in Shore 00 units)",
            "stage": config.stage, "config": config.to_dict(), "seed": config.seed, "command": command_line(),
            "data": data.dataset, "init": None if init is None else {"path": str(init), "model_id": init_card and
                                                                    init_card.get("model_id")},
            "history": output.result.history, "best_epoch": output.result.best_epoch,
            "train_seconds": round(output.result.seconds, 1), "metrics": output.metrics, **extra}


def pretrain(config: TrainConfig, data_root: Path | str, out: Path | str | None, init: Path | str | None = None,
             backbone_weights: Path | str | None = None, limit: int | None = None,
             log: Callable[[str], None] = print) -> RunOutput:
    """Train on the train split (its first `limit` presses, if given), select on val, score the test
    split; save to `out` (if given)."""
    model, init_card = initial_model(config, init, backbone_weights)
    data = encoded(data_root, config)
    parts = {s: data.where(lambda r, s=s: r.split == s) for s in ("train", "val", "test")}
    parts["train"] = parts["train"].subset(range(min(limit or len(parts["train"]), len(parts["train"]))))
    log(f"pretrain {config.arch}: {len(parts['train'])} train, {len(parts['val'])} val, {len(parts['test'])} test")
    result = train(model, config, parts["train"], parts["val"], log)
    metrics = {"test": scores(predict(model, parts["test"]), parts["test"].shore00)}
    output = RunOutput(model, result, metrics)
    if out is not None:
        save_checkpoint(out, model, card_for(config, output, data, init_card, init, train_presses=len(parts["train"])))
    return output


def data_roots(path: Path | str | None) -> list[Path]:
    """The dataset folders of a card's data path: a checkpoint trained on several sets names them all, comma-joined
    (`encoded_all`)."""
    return [] if not path else [Path(p) for p in str(path).split(",")]


def rehearsal_set(config: TrainConfig, init_card: dict | None, n_finetune: int,
                  root: Path | str | None = None) -> tuple[EncodedSet | None, dict | None]:
    """`config.rehearsal` × `n_finetune` presses drawn (seeded) from the train split of the data `init`
    was pretrained on (or `root`), and a record of them for the card; (None, None) when off."""
    if config.rehearsal <= 0:
        return None, None
    root = root or (init_card or {}).get("data", {}).get("path")
    roots = data_roots(root)
    if not roots or not all(Path(r).is_dir() for r in roots):
        raise CheckpointError(f"rehearsal needs the pretraining data; {root!r} is not a dataset folder")
    pool = encoded_all(roots, config).where(lambda r: r.split == "train")
    k = min(len(pool), round(config.rehearsal * n_finetune))
    keep = np.sort(np.random.default_rng(config.seed).choice(len(pool), k, replace=False))
    return pool.subset(keep), {"path": str(root), "name": pool.dataset.get("name"), "presses": int(k)}


def finetune(config: TrainConfig, data_root: Path | str | Sequence[Path | str], init: Path | str,
             out: Path | str | None,
             exclude_groups: tuple[str, ...] = (), limit: int | None = None, rehearsal_root: Path | str | None = None,
             log: Callable[[str], None] = print) -> RunOutput:
    """Fine-tune `init` on every object not in `exclude_groups` (val split for selection), with
    `config.rehearsal` pretraining presses per fine-tuning press mixed in (selection still on the
    fine-tuning objects' val presses only). Presses whose contact rule never fired (an arm press on a
    fruit that rolled away) carry no touch of the object and are left out. Several `data_root`s are
    fine-tuned on together."""
    model, init_card = initial_model(config, init, None)
    data = encoded_all([data_root] if isinstance(data_root, (str, Path)) else data_root, config)
    use = data.where(lambda r: r.group not in exclude_groups and r.contact_fired)
    train_set, val_set = use.where(lambda r: r.split != "val"), use.where(lambda r: r.split == "val")
    train_set = train_set.subset(range(min(limit or len(train_set), len(train_set))))
    replay, replay_record = rehearsal_set(config, init_card, len(train_set), rehearsal_root)
    log(f"finetune {config.arch}: {len(train_set)} train (+{len(replay or ())} rehearsal), {len(val_set)} val,"
        f" held out {list(exclude_groups)}")
    result = train(model, config, train_set if replay is None else train_set.concat(replay), val_set, log)
    metrics = {"val": scores(predict(model, val_set), val_set.shore00)}
    output = RunOutput(model, result, metrics)
    if out is not None:
        save_checkpoint(out, model, card_for(config, output, data, init_card, init, exclude_groups=list(exclude_groups),
                                             train_presses=len(train_set), rehearsal=replay_record))
    return output


def leave_one_out(config: TrainConfig, data_root: Path | str, init: Path | str,
                  log: Callable[[str], None] = print) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """object → (predictions, truths) of that object after fine-tuning `init` on the other objects."""
    data = encoded(data_root, config)
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for group in sorted({r.group for r in data.rows}):
        run = finetune(replace(config), data_root, init, None, exclude_groups=(group,), log=log)
        held = data.where(lambda r, g=group: r.group == g)
        out[group] = (predict(run.model, held, mirror=config.augmentation.mirror_reading), np.asarray(held.shore00))
        log(f"held out {group}: {scores(*out[group])}")
    return out
