"""`brachi examples DIR`: a copy of the shipped behaviours and scenarios to edit."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.assets import copy_examples
from brachi.cli.console import fail
from brachi.config.schema import write_schemas

EXAMPLE = "brachi examples my-ladders && brachi learn my-ladders/scenarios/overhand.yaml"


def examples(
    dest: Annotated[Path, typer.Argument(
        metavar="DIR", help="Folder for behaviours/, scenarios/ and schemas/ (made if "
        "needed; no file in it is overwritten).", show_default=False)],
) -> None:
    """Copy the shipped behaviour and scenario files into DIR to edit, with the JSON Schemas
    their first lines name for editors.

    The scenarios name their behaviour files by relative path (../behaviours/...), so the
    copies run as they are: `brachi learn DIR/scenarios/overhand.yaml`. A shipped scenario
    also runs by name from anywhere: `brachi learn overhand`.
    """
    if dest.exists() and not dest.is_dir():
        fail(f"{dest}:1:1: '{dest}' is a file: give a folder")
    try:
        written = copy_examples(dest)
    except FileExistsError as err:
        fail(f"{dest}:1:1: {err}")
    except OSError as err:
        fail(f"{dest}:1:1: cannot write there: {err.strerror}", code=1)
    schemas = write_schemas(dest / "schemas")
    typer.echo(f"wrote {len(written)} behaviour and scenario files and {len(schemas)} "
               f"schemas into {dest}")
