"""`brachi report RUN_DIR`: report.html and report.md again (`brachi.jobs.make_report`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, fail, interruptible, say_report

EXAMPLE = "brachi report runs/overhand-20250101-120000"


def report(
    run_dir: Annotated[
        Path, typer.Argument(metavar="RUN_DIR", help="Run folder of `brachi learn`.",
                             show_default=False),
    ],
    workers: Annotated[int | None, typer.Option(
        min=1, max=256, help="Figures drawn at once (processes); default: the cores. The "
        "figures do not depend on it.", show_default=False)] = None,
) -> None:
    """Rebuild report.html and report.md of a learn run from its saved results.

    Reads result.json, resolved_config.json and states/ only: no trial is run, nothing is
    learned.
    """
    from brachi.jobs import make_report
    from brachi.report import ReportError

    try:
        with config_errors(), interruptible(lambda: None):
            built = make_report(run_dir, workers)
    except ReportError as err:
        fail(str(err))
    say_report(built)
