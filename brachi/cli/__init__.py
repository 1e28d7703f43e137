"""The ``brachi`` command: the one place that prints and exits.

Each command is a module here (``brachi/cli/NAME.py``, the function NAME and its EXAMPLE) that
parses its arguments, makes one library call (mostly into `brachi.jobs`), prints and exits;
what they share is `brachi.cli.console`. Results go to stdout, diagnostics and progress to
stderr. Bad input (a ``ConfigError``) prints ``file:line:col: path: message`` lines and exits
2 with no traceback. MuJoCo, dm_control and the learner are imported inside the commands that
need them, so ``--help`` and ``check`` stay quick. Nothing outside this package imports it.
"""

from __future__ import annotations

import atexit
import os
import sys
import threading
from typing import Annotated, NoReturn

import typer

import brachi
from brachi.cli import (
    check,
    compare,
    diff,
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

__all__ = ["app", "main"]

COMMANDS = (learn, trial, check, tree, model, sweep, replay, report, compare, schema, view, diff)

app = typer.Typer(
    name="brachi",
    help="Learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003).",
    epilog="Example: `brachi learn scenarios/overhand.yaml --max-steps 3`",
    no_args_is_help=True,
    add_completion=True,
    rich_markup_mode="markdown",
    pretty_exceptions_show_locals=False,
)


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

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


def main() -> None:
    """Entry point of the ``brachi`` console script."""
    try:
        app()
    except SystemExit as done:
        _exit(done.code)


def _exit(code: object) -> NoReturn:
    """End the process with `code` (SystemExit's): the exit handlers run and the output is
    flushed, then the process ends without tearing its modules down one by one (MuJoCo's,
    dm_control's and pydantic's take a few tenths of a second, longer than many a command).
    Every file a command writes is closed when it returns. With a thread still running (a
    library's) or a profiler, tracer or debugger watching (it writes its own results as the
    interpreter ends), the interpreter ends as usual."""
    if threading.active_count() > 1 or sys.getprofile() is not None or sys.gettrace() is not None:
        sys.exit(code)
    if code is None:
        status = 0
    elif isinstance(code, int):
        status = code
    else:
        print(code, file=sys.stderr)
        status = 1
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more can be said
            pass
    os._exit(status)
