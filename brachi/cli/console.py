"""What every command shares: the consoles, failing with an exit code, bad input as
``file:line:col`` lines, number formatting, the trial lines, the common options."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from rich.console import Console

from brachi.config import ConfigError
from brachi.learning import LearnerUnavailable
from brachi.runs import RunFolderError
from brachi.views import num

if TYPE_CHECKING:
    from brachi.engine.trial import TrialResult
    from brachi.report import Report

__all__ = ["ScenarioArg", "SetOption", "catch_state", "catch_word", "config_errors", "fail",
           "num", "say_report", "stderr", "stdout", "trial_line"]

ScenarioArg = Annotated[
    Path, typer.Argument(metavar="SCENARIO", help="Scenario YAML file.", show_default=False)
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        "-s",
        metavar="KEY=VALUE",
        help="Override one scenario value by its dotted key, e.g. ladder.spacing=0.45. Repeatable.",
        show_default=False,
    ),
]


def stdout(piped_wrap: bool = True) -> Console:
    """Results. With `piped_wrap` False, long lines are not wrapped at a fixed width when
    stdout is not a terminal (a pipe or a file gets each line whole)."""
    if not piped_wrap and not sys.stdout.isatty():  # tables as wide as they need, up to 160
        return Console(highlight=False, soft_wrap=True, width=160)
    return Console(highlight=False)


def stderr(piped_wrap: bool = True) -> Console:
    """Diagnostics and progress; `piped_wrap` as for `stdout`."""
    if not piped_wrap and not sys.stderr.isatty():
        return Console(stderr=True, highlight=False, soft_wrap=True)
    return Console(stderr=True, highlight=False)


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``message`` to stderr, unformatted, and exit with ``code``."""
    typer.echo(message, err=True)
    raise typer.Exit(code)


@contextmanager
def config_errors() -> Iterator[None]:
    """Bad input ends here: its problems on stderr, exit code 2, no traceback. A run folder
    that cannot serve (brachi.runs.folder.RunFolderError, brachi.jobs.JobError) and a learner
    whose optional package is missing (brachi.learning.LearnerUnavailable) too."""
    try:
        yield
    except (ConfigError, RunFolderError, LearnerUnavailable) as err:
        fail(str(err))


def catch_state(trial: TrialResult) -> str:
    """held (caught and hung from the target bar alone), caught (but not held) or missed."""
    if trial.caught and trial.held:
        return "held"
    return "caught" if trial.caught else "missed"


def catch_word(trial: TrialResult) -> str:
    """`catch_state` as rich markup, all three words of one width."""
    state = catch_state(trial)
    colour = {"held": "green", "caught": "yellow", "missed": "red"}[state]
    return f"[{colour}]{state:<6}[/]"


def trial_line(result: TrialResult) -> str:
    """One trial in a line: catch, hold, bar to bar, cost, catch numbers, failure."""
    catch = f"yes at {result.catch_time:.3f} s" if result.catch_time is not None else "no"
    b2b = "-" if result.bar_to_bar is None else f"{result.bar_to_bar:.3f} s"
    line = (f"caught: {catch}, held: {'yes' if result.held else 'no'}, bar to bar: {b2b}, "
            f"cost {result.cost:.3f}")
    if result.closest_approach is not None:
        line += f", closest approach {result.closest_approach:.4f} m"
    if result.catch_work is not None:
        line += (f", catch work {result.catch_work:+.2f} J, peak wrist force "
                 f"{result.catch_peak_force:.0f} N")
    return line + (f", failure: {result.failure}" if result.failure else "")


def say_report(built: Report) -> None:
    """The report's files on stdout, each figure skipped (and why) on stderr."""
    typer.echo(f"report: {built.html} and {built.markdown} ({len(built.figures)} figures)")
    for name, why in built.skipped.items():
        typer.echo(f"skipped figure {name}.png: {why}", err=True)
