"""`tactex dataset ...`: generate the hardness and MULSA datasets on the simulated rig and show their cards."""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer(help="Hardness and MULSA datasets generated on the simulated rig.", no_args_is_help=True)


@app.command()
def generate(
    name: Annotated[str, typer.Argument(help="hardness-pretrain, hardness-finetune, fruit-ripeness,"
                                        " hardness-unseen-shapes, mulsa-packing, mulsa-packing-compliant"
                                        " or mulsa-pouring")],
    out: Annotated[Path, typer.Option("--out", help="dataset folder (created; existing presses are kept)")],
    n: Annotated[int | None, typer.Option("--n", min=1, help="presses to plan (default: the full dataset)")] = None,
    workers: Annotated[int, typer.Option("--workers", min=1, help="worker processes")] = 1,
    seed: Annotated[int, typer.Option("--seed", help="dataset seed")] = 0,
    episodes: Annotated[int | None, typer.Option("--episodes", min=1, help="MULSA datasets: episodes to record"
                                                 " (default: the full dataset)")] = None,
    policy: Annotated[Path | None, typer.Option("--policy", help="MULSA datasets: a trained policy drives the"
                                                " episodes recorded now, the expert labels them (DAgger)")] = None,
    beta: Annotated[float, typer.Option("--beta", min=0.0, max=1.0, help="with --policy: share of steps the"
                                        " expert's action is executed instead")] = 0.0,
    prior_correction: Annotated[float, typer.Option("--prior-correction", min=0.0, help="with --policy: the"
                                                    " policy decides with this prior-correction weight, as"
                                                    " `tactex eval mulsa --prior-correction`")] = 0.0,
) -> None:
    """Generate dataset NAME into --out; resumable: presses or episodes already on disk are skipped."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco (the MULSA tasks render)
    runners = _runners()
    if name not in runners:
        raise typer.BadParameter(f"unknown dataset {name!r}; known: {', '.join(sorted(runners))}")
    command = " ".join(["tactex", *sys.argv[1:]]) if Path(sys.argv[0]).name == "tactex" else \
        f"tactex dataset generate {name} --out {out} --n {n} --episodes {episodes} --workers {workers} --seed {seed}"
    if policy is not None and runners[name] is not _mulsa:
        raise typer.BadParameter("--policy drives MULSA episodes; a hardness dataset has none")
    extra = {} if policy is None else {"policy": policy, "beta": beta, "prior_correction": prior_correction}
    print(json.dumps(runners[name](name, out, n if episodes is None else episodes, workers, seed, command, **extra)))


def _hardness(name: str, out: Path, n: int | None, workers: int, seed: int, command: str) -> dict:
    from services.tactile.datasets import generate as run

    result = run(name, out, n=n, workers=workers, seed=seed, command=command)
    return {"out": str(result.out), "planned": result.planned, "written": result.written,
            "skipped": result.skipped, "seconds": round(result.seconds, 2),
            "mean_press_s": round(result.press_seconds, 3)}


def _mulsa(name: str, out: Path, episodes: int | None, workers: int, seed: int, command: str,
           policy: Path | None = None, beta: float = 0.0, prior_correction: float = 0.0) -> dict:
    from services.mulsa.datasets import generate as run
    from services.mulsa.datasets.dagger import Rollout

    rollout = None if policy is None else Rollout(policy, beta, prior_correction)
    result = run(name, out, episodes=episodes, workers=workers, seed=seed, command=command, rollout=rollout)
    return {"out": str(result.out), "planned": result.planned, "written": result.written,
            "skipped": result.skipped, "seconds": round(result.seconds, 2),
            "mean_episode_s": round(result.episode_seconds, 2)}


def _runners() -> dict[str, Callable[..., dict]]:
    """Dataset name → generator: the hardness generators and the MULSA demonstration datasets."""
    from services.mulsa.datasets.generate import DATASETS
    from services.tactile.datasets.generators import GENERATORS

    return {**{name: _hardness for name in GENERATORS}, **{name: _mulsa for name in DATASETS}}


@app.command()
def info(folder: Annotated[Path, typer.Argument(help="a dataset folder")]) -> None:
    """Print the dataset card (card.json) of FOLDER."""
    card = folder / "card.json"
    if not card.is_file():
        print(f"no card.json in {folder} (generation not finished?)", file=sys.stderr)
        raise typer.Exit(1)
    print(card.read_text(), end="")
