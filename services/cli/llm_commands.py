"""`tactex parse TEXT`: the request parser of the llm service, offline, printing the plan as JSON."""

from __future__ import annotations

import sys
from typing import Annotated

import typer


def parse(text: Annotated[str, typer.Argument(help='a request, e.g. "which banana is ripest?"')]) -> None:
    """Print the analysis plan of TEXT as JSON; exit 1 with the reason (and help) when it gives none."""
    from services.llm.parser import NotARequest, Parser, UnknownObject

    try:
        plan = Parser().parse(text)
    except (NotARequest, UnknownObject) as exc:
        print(exc.message, file=sys.stderr)
        raise typer.Exit(1) from exc
    print(plan.model_dump_json(indent=2))
