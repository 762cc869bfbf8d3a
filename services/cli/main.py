"""The `tactex` command line: the one entry point (`make` wraps it)."""

from __future__ import annotations

import json
import sys

import typer

from services.cli import bus_commands, schema_commands
from services.core.runtime import run_loop

app = typer.Typer(help="TactEx platform: robot software that sees, hears and feels.", no_args_is_help=True,
                  add_completion=False, pretty_exceptions_enable=False)
app.add_typer(schema_commands.app, name="schemas")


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
def status(as_json: bool = typer.Option(False, "--json", help="print JSON instead of a table")) -> None:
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
def topics() -> None:
    """Print every topic and query of the registry as markdown tables (as in the README)."""
    print(bus_commands.topic_table())


@app.command()
def analyze(text: str, timeout: float = typer.Option(600.0, help="seconds to wait for the answer")) -> None:
    """Ask a question ("which banana is ripest?"), follow the job and print the answer."""
    code = run_loop(bus_commands.analyze(text, timeout))
    sys.exit(code)


def main() -> None:
    app()
