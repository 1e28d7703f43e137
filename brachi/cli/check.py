"""`brachi check FILE...`: validate scenario, behaviour and sweep files."""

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
                       help="Scenario, behaviour or sweep YAML files (a scenario has "
                       "'behaviour:', a sweep 'axes:').",
                       show_default=False),
    ],
) -> None:
    """Validate scenario, behaviour and sweep files: 'ok FILE' for each good one, exit 2 if any
    is bad."""
    from brachi.config.kinds import check_file

    bad = False
    for path in files:
        try:
            check_file(path)
        except ConfigError as err:
            typer.echo(str(err), err=True)
            bad = True
        else:
            typer.echo(f"ok {path}")
    if bad:
        raise typer.Exit(2)
