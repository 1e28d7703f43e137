"""``brachi schema``: write (or check) the JSON Schemas of brachi's YAML files."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import fail
from brachi.config.schema import stale_schemas, write_schemas

EXAMPLE = "brachi schema --out schemas"


def schema(
    out: Annotated[Path, typer.Option(
        "--out", "-o", help="Folder for KIND.schema.json (made if needed).")] = Path("schemas"),
    check: Annotated[bool, typer.Option(
        "--check", help="Write nothing; exit 1 if a schema in --out is missing or stale.")] = False,
) -> None:
    """Write behaviour, scenario and sweep .schema.json files, made from brachi's models.

    Editors that use the YAML language server (VS Code's YAML extension, among others) then
    complete keys, show each key's description and units, and flag mistakes as you type, in
    every YAML file whose first line names its schema:
    `# yaml-language-server: $schema=../schemas/behaviour.schema.json`. Checks that span
    files (joint names, ranges, markers) stay with `brachi check`.
    """
    if out.exists() and not out.is_dir():
        fail(f"--out:1:1: '{out}' is a file: give a folder for the schemas")
    if check:
        stale = stale_schemas(out)
        for path in stale:
            typer.echo(f"stale: {path} (run `brachi schema --out {out}`)", err=True)
        if stale:
            raise typer.Exit(1)
        typer.echo(f"up to date: {out}")
        return
    for path in write_schemas(out):
        typer.echo(f"wrote {path}")
