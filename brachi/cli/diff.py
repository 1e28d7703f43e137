"""`brachi diff A.yaml B.yaml`: two behaviour trees side by side (`brachi.views.diff`)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, stdout

EXAMPLE = "brachi diff behaviours/overhand.yaml behaviours/sidehand.yaml"


def diff(
    a: Annotated[Path, typer.Argument(metavar="A.yaml", help="Behaviour YAML file (or a "
                                      "scenario, meaning its behaviour file).",
                                      show_default=False)],
    b: Annotated[Path, typer.Argument(metavar="B.yaml", help="The behaviour file to compare "
                                      "with A.", show_default=False)],
    as_json: Annotated[bool, typer.Option("--json", help="Print the differences as JSON.")] = False,
) -> None:
    """Show two behaviour trees side by side, resolved through `extends`.

    Lists the behaviours added, removed and changed; within a changed one, its knots side by
    side with the changed times and angles highlighted, and changes of group, amplitude and
    timing coefficients and onset; then joint groups, coordinator starts and releases,
    posture, end. Exit code as diff(1): 0 the same, 1 different, 2 bad input.
    """
    from brachi.config.diff import diff_trees
    from brachi.views.diff import behaviour_tree, render

    with config_errors():
        ta, tb = behaviour_tree(a), behaviour_tree(b)
    result = diff_trees(ta, tb)
    if as_json:
        typer.echo(json.dumps({"file_a": os.fspath(a), "file_b": os.fspath(b),
                               **result.as_dict()}, indent=2))
    else:
        stdout().print(render(result, ta, tb, os.fspath(a), os.fspath(b)))
    raise typer.Exit(0 if result.same else 1)
