"""`brachi tree FILE`: the behaviour tree (`brachi.views.tree`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, stdout
from brachi.config.kinds import load_any

EXAMPLE = "brachi tree behaviours/overhand.yaml"


def tree(
    file: Annotated[
        Path,
        typer.Argument(metavar="FILE", help="Scenario or behaviour YAML file.", show_default=False),
    ],
) -> None:
    """Show the behaviour tree: coordinators, behaviours, joints, coefficients and knots."""
    from brachi.views.tree import origin_marks, tree_view

    with config_errors():
        scenario, behaviours = load_any(file)
        marks = origin_marks(file)  # where each part is from, when the file extends another
    learned = list(scenario.learning.coefficients) if scenario else []
    stdout().print(tree_view(behaviours, set(learned), marks))
    if learned:
        stdout().print(f"{scenario.name} learns (bold): {', '.join(learned)}")
