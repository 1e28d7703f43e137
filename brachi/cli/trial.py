"""`brachi trial SCENARIO`: one trial (`brachi.jobs.trial_job`), its indices and its catch."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.table import Table

from brachi.cli.console import (
    ScenarioArg,
    SetOption,
    config_errors,
    interruptible,
    num,
    stdout,
    trial_line,
)

if TYPE_CHECKING:
    from brachi.config import Scenario
    from brachi.engine.trial import TrialResult

EXAMPLE = ("brachi trial scenarios/overhand.yaml --coefficients "
           "runs/overhand-20250101-120000/learned.yaml")


def trial(
    scenario: ScenarioArg,
    set_: SetOption = None,
    coefficients: Annotated[
        Path | None,
        typer.Option(help="A learned.yaml (a mapping with 'coefficients:') whose values to run.",
                     show_default=False),
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print the trial's summary as JSON.")
    ] = False,
) -> None:
    """Run one trial and print its indices, errors, catch, hold and bar-to-bar time."""
    from brachi.jobs import trial_job

    with config_errors(), interruptible(lambda: None):
        spec, result = trial_job(scenario, set_ or (), coefficients)
    if as_json:
        typer.echo(json.dumps(result.summary(), indent=2))
        return
    console = stdout()
    console.print(_trial_table(spec, result))
    console.print(trial_line(result), soft_wrap=True, markup=False)


def _trial_table(scenario: Scenario, result: TrialResult) -> Table:
    table = Table(title="performance indices (m or rad)")
    for column in ("index", "p", "p*", "e = p* - p", "tolerance", "ok"):
        table.add_column(column, justify="left" if column in ("index", "ok") else "right")
    for name, spec in scenario.indices.items():
        ok = result.within_tolerance.get(name, False)
        table.add_row(name, num(result.performance[name]), num(spec.target),
                      num(result.errors[name]), num(spec.tolerance, signed=False),
                      "[green]yes[/]" if ok else "[red]no[/]")
    return table
