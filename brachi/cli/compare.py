"""`brachi compare`: learners against each other over seeds, with tracker noise on and off."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, interruptible, stderr, stdout
from brachi.learning import LEARNERS
from brachi.views.compare import compare_table, run_outcome

EXAMPLE = "brachi compare scenarios/overhand.yaml --learners newton,broyden,cma --seeds 5"



def compare(
    scenario: Annotated[Path, typer.Argument(metavar="SCENARIO", help="Scenario YAML file.",
                                             show_default=False)],
    learners: Annotated[str | None, typer.Option(
        help=f"Comma-separated learners, of: {', '.join(LEARNERS)}; default: every one that "
        "can run here.", show_default=False)] = None,
    seeds: Annotated[int, typer.Option(
        min=1, max=100, help="Runs per learner and noise setting, with seeds 0..K-1.")] = 5,
    noise: Annotated[str, typer.Option(
        help="Tracker noise: on (the scenario's tracker.noise, or 0.002 m if it sets none), "
        "off, or both.")] = "on",
    budget: Annotated[int, typer.Option(
        min=1, max=1000, help="Trials a run may spend at most.")] = 60,
    workers: Annotated[int, typer.Option(
        min=1, max=64, help="Processes running trials (default: up to 2 cores).",
        show_default=False)] = min(2, os.cpu_count() or 1),
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="Output folder; default runs/compare-NAME-YYYYmmdd-HHMMSS. Must be "
        "empty.", show_default=False)] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", "-s", metavar="KEY=VALUE", help="Override a scenario value. Repeatable.",
        show_default=False)] = None,
) -> None:
    """Run each learner for seeds 0..K-1 and tabulate trials to a held catch.

    A run's trials to success count to its first trial that caught and held (any trial, probes
    included); the "own" columns count to the first held catch at a point the learner put
    forward as its answer, where `brachi learn` stops; "to tol" counts to the first held catch
    with every index within tolerance, "misses after" the trials after a run's first held
    catch that missed. Writes compare.json and compare.png (cost against trial) into the
    output folder.
    """
    from brachi.studies.compare import NOISE_SETTINGS, compare_job

    names = _learner_names(learners)
    if noise not in NOISE_SETTINGS:
        raise typer.BadParameter("must be on, off or both", param_hint="--noise")
    err = stderr(piped_wrap=False)  # one line a run, whole, in a log file too

    def progress(run: dict) -> None:
        err.print(f"{run['learner']:<8} noise {run['noise']:<3} seed {run['seed']:>2}: "
                  f"{run_outcome(run)}, {run['n_trials']} trials run, "
                  f"{run['total_wall_s']:.1f} s", markup=False)

    with config_errors(), interruptible(lambda: None):
        folder, doc = compare_job(scenario, names, seeds, noise, budget, workers, out,
                                  tuple(set_ or ()), on_run=progress)
    console = stdout(piped_wrap=False)
    console.print(compare_table(doc))
    console.print(f"wrote {folder / 'compare.json'} and {folder / 'compare.png'}",
                  markup=False, soft_wrap=True)


def _learner_names(learners: str | None) -> list[str]:
    """--learners as names, each known and given once; every runnable one when not given
    (one whose optional package is missing is skipped, with a line why)."""
    from brachi.learning import runnable_learners

    if learners is None:
        runnable, skipped = runnable_learners()
        for why in skipped:
            stderr().print(f"skipping: {why}", markup=False, soft_wrap=True)
        learners = ",".join(runnable)
    names = [n.strip() for n in learners.split(",")]
    unknown = [n for n in names if n and n not in LEARNERS]
    if unknown or not any(names):
        raise typer.BadParameter(f"unknown learner(s) {', '.join(unknown) or '(none)'}; "
                                 f"known: {', '.join(LEARNERS)}", param_hint="--learners")
    twice = [n for i, n in enumerate(names) if n in names[:i] or not n]
    if twice:  # a run per learner: one named twice, or an empty name, would be dropped
        raise typer.BadParameter(f"'{twice[0]}' is named twice" if twice[0] else
                                 "an empty name between commas", param_hint="--learners")
    return names
