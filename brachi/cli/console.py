"""What every command shares: the consoles, failing with an exit code, bad input as
``file:line:col`` lines, number formatting, the trial lines, the common options."""

from __future__ import annotations

import errno
import signal
import sys
from collections.abc import Callable, Iterator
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

__all__ = ["Interrupted", "ScenarioArg", "SetOption", "catch_state", "catch_word",
           "config_errors", "fail", "file_system_says", "interruptible", "num",
           "raise_interrupted", "say_report", "span", "stderr", "stdout", "trial_line"]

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


def span(text: str, option: str) -> tuple[float, float]:
    """An option's LOW:HIGH (m) as two numbers; a usage error naming `option` otherwise."""
    low, sep, high = text.partition(":")
    try:
        if not sep:
            raise ValueError
        return float(low), float(high)
    except ValueError:
        raise typer.BadParameter(f"LOW:HIGH in m (0.30:0.50), got {text!r}",
                                 param_hint=option) from None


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
    except OSError as err:  # the file system said no: where, and why, in a line
        fail(*file_system_says(err))


MACHINE = {errno.ENOSPC, errno.EDQUOT, errno.EIO, errno.ENOMEM, errno.EMFILE, errno.ENFILE}
"""errno values of a failure of the machine (exit 1), not of what was asked (exit 2)."""


def file_system_says(err: OSError) -> tuple[str, int]:
    """An OSError as a ``PATH:1:1: message`` line and its exit code: 1 for a failure of the
    machine (a full disk, an I/O error), 2 for a folder that cannot serve (read-only,
    vanished, not a folder)."""
    where = err.filename or "brachi"
    why = {errno.EROFS: "the file system is read-only", errno.EACCES: "permission denied",
           errno.EPERM: "permission denied", errno.ENOENT: "no such file or folder (it "
           "vanished?)", errno.ENOSPC: "no space left on the device",
           errno.EDQUOT: "the disk quota is exceeded"}.get(err.errno, err.strerror or str(err))
    return f"{where}:1:1: cannot write or read there: {why}", 1 if err.errno in MACHINE else 2


@contextmanager
def interruptible(resume: Callable[[], str | None]) -> Iterator[None]:
    """Ctrl-C or SIGTERM (`brachi.cli.main` turns it into `Interrupted`) ends the command with
    a line on what was kept and how to go on (`resume()`: the command that continues it, or
    None), exit 130 (Ctrl-C) or 143 (SIGTERM), no traceback. Every file written is whole:
    trials.jsonl and moves.jsonl a line per trial, the others written atomically."""
    try:
        yield
    except KeyboardInterrupt as err:
        signum = err.signum if isinstance(err, Interrupted) else signal.SIGINT
        how = resume()
        typer.echo(f"interrupted ({signal.Signals(signum).name}): every file written is "
                   "whole" + (f"; `{how}` goes on from there" if how else ""), err=True)
        raise typer.Exit(128 + signum) from None


class Interrupted(KeyboardInterrupt):
    """A signal asking the command to stop (SIGTERM), raised where the main thread is."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def raise_interrupted(signum: int, frame: object) -> None:
    """The SIGTERM handler: stop as Ctrl-C does, with the signal's number."""
    raise Interrupted(signum)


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
