"""The `tactex` command line: the one entry point (`make` wraps it)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from services.cli import (
    analyze_command,
    bus_commands,
    calibrate_command,
    dataset_command,
    hardness_commands,
    llm_commands,
    mulsa_commands,
    rig_commands,
    schema_commands,
    segmentation_commands,
    tactile_commands,
)
from services.cli.docs import replace_section
from services.core.errors import ServiceError
from services.core.runtime import run_loop

app = typer.Typer(help="TactEx platform: robot software that sees, hears and feels.", no_args_is_help=True,
                  add_completion=False, pretty_exceptions_enable=False)
app.add_typer(schema_commands.app, name="schemas")
app.add_typer(rig_commands.app, name="rig")
app.add_typer(tactile_commands.app, name="tactile")
app.add_typer(dataset_command.app, name="dataset")
app.add_typer(hardness_commands.train_app, name="train")
app.add_typer(hardness_commands.eval_app, name="eval")
hardness_commands.train_app.command("segmentation")(segmentation_commands.train)
hardness_commands.train_app.command("segmentation-shape")(segmentation_commands.train_shape)
hardness_commands.eval_app.command("segmentation")(segmentation_commands.evaluate)
hardness_commands.train_app.command("mulsa")(mulsa_commands.train)
hardness_commands.eval_app.command("mulsa")(mulsa_commands.evaluate)
app.command()(calibrate_command.calibrate)
app.command("parse")(llm_commands.parse)


@app.command()
def up() -> None:
    """Start the Zenoh router and every configured service (TACTEX_UP_SERVICES); Ctrl-C stops all."""
    from services.core.logging import configure_logging
    from services.core.settings import CoreSettings
    from services.core.supervisor import Supervisor, UpSettings

    core = CoreSettings(log_format="text")
    configure_logging("launcher", core.instance, core.log_level, "text")
    raise typer.Exit(run_loop(Supervisor(UpSettings(), core).run()))


@app.command()
def router() -> None:
    """Run only the Zenoh router (listens on TACTEX_ROUTER_LISTEN, default tcp/127.0.0.1:7447)."""
    from services.core.router import run_router

    run_router()


@app.command()
def status(as_json: Annotated[bool, typer.Option("--json", help="print JSON instead of a table")] = False) -> None:
    """List the live services from Zenoh liveliness, with each instance's health."""
    rows = run_loop(bus_commands.live_services())
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    if not rows:
        print("no live services (is `tactex up` running?)")
        raise typer.Exit(1)
    print(f"{'service':<14} {'instance':<10} {'state':<9} {'pid':>7} {'uptime_s':>9}")
    for row in rows:
        print(f"{row['service']:<14} {row['instance']:<10} {row['state']:<9} {row['pid'] or '-':>7} "
              f"{row['uptime_s'] if row['uptime_s'] is not None else '-':>9}")


@app.command("health-check")
def health_check(service: str, timeout: float = 2.0) -> None:
    """Exit 0 when at least one instance of SERVICE is alive and answers its health query (compose)."""
    ok = run_loop(bus_commands.service_healthy(service, timeout))
    raise typer.Exit(0 if ok else 1)


@app.command()
def topics(write: Annotated[Path | None, typer.Option(help="rewrite the tables between the topics markers")] = None,
           ) -> None:
    """Print every topic and query of the registry as markdown tables (as in the README)."""
    if write is None:
        print(bus_commands.topic_table())
        return
    replace_section(write, "topics", bus_commands.topic_table())


@app.command()
def analyze(
    text: str,
    scene: Annotated[Path | None, typer.Option(help="load this scene file (YAML/JSON) on the rig first")] = None,
    seed: Annotated[int | None, typer.Option(help="load a generated scene with this seed on the rig first")] = None,
    objects: Annotated[int, typer.Option(help="objects in the generated scene (--seed)")] = 3,
    timeout: Annotated[float, typer.Option(help="seconds to wait for the answer")] = 600.0,
) -> None:
    """Ask a question ("which banana is ripest?"), show the job's progress, print the answer and a table."""
    if scene is not None and seed is not None:
        raise typer.BadParameter("give --scene or --seed, not both")
    request = analyze_command.scene_request(scene, seed, objects)
    sys.exit(run_loop(analyze_command.analyze(text, timeout, request)))


def main() -> None:
    try:
        app()
    except ServiceError as exc:  # e.g. no router: a clear line, not a traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
