"""The ``brachi`` command: the one place that prints and exits.

Each command is a module here (``brachi/cli/NAME.py``, the function NAME and its EXAMPLE) that
parses its arguments, makes one library call (mostly into `brachi.jobs`), prints and exits;
what they share is `brachi.cli.console`. Results go to stdout, diagnostics and progress to
stderr. Bad input (a ``ConfigError``) prints ``file:line:col: path: message`` lines and exits
2 with no traceback. MuJoCo, dm_control and the learner are imported inside the commands that
need them, so ``--help`` and ``check`` stay quick. Nothing outside this package imports it.
"""

from __future__ import annotations

import signal
from importlib.metadata import PackageNotFoundError, version
from typing import Annotated

import typer

import brachi
from brachi.cli import (
    check,
    compare,
    diff,
    envelope,
    examples,
    ladder,
    learn,
    model,
    replay,
    report,
    schema,
    sweep,
    tree,
    trial,
    view,
)
from brachi.cli.console import raise_interrupted

__all__ = ["app", "main"]

COMMANDS = (learn, trial, check, tree, model, sweep, envelope, replay, report, compare, schema,
            view, diff, examples)

app = typer.Typer(
    name="brachi",
    help="Learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003).",
    epilog="Example: `brachi learn overhand --max-steps 3`",
    no_args_is_help=True,
    add_completion=True,
    rich_markup_mode="markdown",
    pretty_exceptions_show_locals=False,
)


def _version(value: bool) -> None:
    if value:
        def of(dist: str) -> str:
            try:
                return version(dist)
            except PackageNotFoundError:
                return "not installed"

        # the physics the results depend on (pyproject.toml pins it)
        typer.echo(f"brachi {brachi.__version__} (MuJoCo {of('mujoco')}, dm_control "
                   f"{of('dm-control')})")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    """Learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003)."""


for _module in COMMANDS:
    _name = _module.__name__.rpartition(".")[2]
    app.command(epilog=f"Example: `{_module.EXAMPLE}`")(getattr(_module, _name))
app.add_typer(ladder.app)  # brachi ladder random


def main() -> None:
    """Entry point of the ``brachi`` console script: the command's exit status, after a
    normal interpreter exit (every file closed, every finaliser run). SIGTERM stops a command
    as Ctrl-C does (`brachi.cli.console.interruptible`)."""
    signal.signal(signal.SIGTERM, raise_interrupted)
    app()
