"""``brachi report RUN_DIR``, and the report step of ``brachi learn``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from brachi.config import BehaviourTree, Scenario

if TYPE_CHECKING:
    from brachi.report import Report


def report(
    run_dir: Annotated[
        Path, typer.Argument(metavar="RUN_DIR", help="Run folder of `brachi learn`.",
                             show_default=False),
    ],
) -> None:
    """Rebuild report.html and report.md of a learn run from its saved results.

    Reads result.json, resolved_config.json and states/ only: no trial is run, nothing is
    learned.
    """
    from brachi.report import ReportError, build_report

    try:
        built = build_report(run_dir)
    except ReportError as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(2) from None
    _say(built)


def start_run(run_dir: Path, scenario: Scenario, tree: BehaviourTree) -> dict[str, Any]:
    """Write the resolved config into the run folder; return result.json's ``meta``."""
    from brachi.report.meta import run_meta, write_config

    write_config(run_dir, scenario, tree)
    return run_meta(scenario, tree)


def learn_report(run_dir: Path, scenario: Scenario, tree: BehaviourTree) -> None:
    """After learning: re-run the first and final trials into states/, render, and write the
    report (figures that cannot be made are listed as skipped, with what to install)."""
    from brachi.report import build_report
    from brachi.report.capture import capture

    trials = json.loads((run_dir / "result.json").read_text(encoding="utf-8"))["trials"]
    if trials:
        capture(run_dir, scenario, tree, trials)
    _say(build_report(run_dir))


def _say(built: Report) -> None:
    typer.echo(f"report: {built.html} and {built.markdown} ({len(built.figures)} figures)")
    for name, why in built.skipped.items():
        typer.echo(f"skipped figure {name}.png: {why}", err=True)
