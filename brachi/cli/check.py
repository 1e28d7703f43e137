"""`brachi check FILE...`: validate scenario and behaviour files."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.config import ConfigError

EXAMPLE = "brachi check scenarios/*.yaml behaviours/*.yaml"


def check(
    files: Annotated[
        list[Path],
        typer.Argument(metavar="FILE",
                       help="Scenario or behaviour YAML files (a scenario has 'behaviour:').",
                       show_default=False),
    ],
) -> None:
    """Validate scenario and behaviour files: 'ok FILE' for each good one, exit 2 if any is bad."""
    from brachi.jobs import load_any

    bad = False
    for path in files:
        try:
            load_any(path)
        except ConfigError as err:
            typer.echo(str(err), err=True)
            bad = True
        else:
            typer.echo(f"ok {path}")
    if bad:
        raise typer.Exit(2)
