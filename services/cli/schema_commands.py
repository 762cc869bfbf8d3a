"""`tactex schemas dump|check`: the JSON-schema snapshots of the wire contract."""

from __future__ import annotations

import typer

from schemas import snapshot

app = typer.Typer(help="JSON-schema snapshots of every wire message.", no_args_is_help=True)


@app.command()
def dump() -> None:
    """Regenerate schemas/snapshots/*.json from the models."""
    for path in snapshot.dump():
        print(path)


@app.command()
def check() -> None:
    """Exit 1 if any model differs from its checked-in snapshot."""
    stale = snapshot.stale_snapshots()
    if stale:
        print("snapshots out of date (run `tactex schemas dump`): " + ", ".join(stale))
        raise typer.Exit(1)
    print("snapshots up to date")
