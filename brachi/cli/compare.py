"""`brachi compare`: learners against each other over seeds, with tracker noise on and off."""

from __future__ import annotations

import json
import os
from datetime import datetime
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from brachi.learning import LEARNERS

DEFAULT_LEARNERS = ",".join(LEARNERS)


def compare(
    scenario: Annotated[Path, typer.Argument(metavar="SCENARIO", help="Scenario YAML file.",
                                             show_default=False)],
    learners: Annotated[str, typer.Option(
        help=f"Comma-separated learners, of: {', '.join(LEARNERS)}.")] = DEFAULT_LEARNERS,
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
    forward as its answer, where `brachi learn` stops. Writes compare.json and
    compare.png (error against trial) into the output folder.
    """
    from brachi.cli import _config_errors, _run_folder, _stderr
    from brachi.config import load_scenario
    from brachi.learning.session import write_atomic
    from brachi.studies.compare import NOISE_SETTINGS
    from brachi.studies.compare import compare as run_compare

    names = [n.strip() for n in learners.split(",") if n.strip()]
    unknown = [n for n in names if n not in LEARNERS]
    if unknown or not names:
        raise typer.BadParameter(f"unknown learner(s) {', '.join(unknown) or '(none)'}; "
                                 f"known: {', '.join(LEARNERS)}", param_hint="--learners")
    if noise not in NOISE_SETTINGS:
        raise typer.BadParameter("must be on, off or both", param_hint="--noise")
    with _config_errors():
        spec, tree = load_scenario(scenario, set_ or ())
    folder = _run_folder(out or Path("runs") / (
        f"compare-{spec.name.replace(' ', '_')}-{datetime.now():%Y%m%d-%H%M%S}"), spec.name)
    folder.mkdir(parents=True, exist_ok=True)
    err = _stderr()

    def progress(run: dict) -> None:
        got = f"success at trial {run['trials']}" if run["success"] else "no success"
        err.print(f"{run['learner']:<8} noise {run['noise']:<3} seed {run['seed']:>2}: {got}, "
                  f"{run['n_trials']} trials run, {run['total_wall_s']:.1f} s", markup=False)

    doc = run_compare(spec, tree, names, seeds, noise, budget, workers, on_run=progress)
    write_atomic(folder / "compare.json", json.dumps(doc, indent=2) + "\n")
    figure = folder / "compare.png"
    plot_errors(doc, figure)
    console = Console(highlight=False)
    console.print(compare_table(doc))
    console.print(f"wrote {folder / 'compare.json'} and {figure}", markup=False,
                  soft_wrap=True)


def compare_table(doc: dict) -> Table:
    """The rich table of a compare.json document."""
    budget = doc["budget"]
    table = Table(title=f"{doc['scenario']}: trials to a held catch, seeds "
                  f"0..{len(doc['seeds']) - 1}, budget {budget} trials",
                  caption="own: counted at the learner's own estimate, where `brachi learn` "
                  "stops", collapse_padding=True)
    for column in ("learner", "noise", "success", "median\ntrials", "worst\ntrials",
                   "median\nwall s", "own\nsuccess", "own\nmedian", "own\nworst"):
        table.add_column(column, justify="left" if column in ("learner", "noise") else "right",
                         no_wrap=True)
    for entry in doc["learners"].values():
        est = entry["estimate"]
        table.add_row(entry["learner"], entry["noise"], f"{entry['success_rate']:.0%}",
                      _count(entry["median_trials"], budget),
                      _count(entry["worst_trials"], budget),
                      "-" if entry["median_wall_s"] is None else f"{entry['median_wall_s']:.2f}",
                      f"{est['success_rate']:.0%}", _count(est["median_trials"], budget),
                      _count(est["worst_trials"], budget))
    return table


def markdown_table(doc: dict) -> str:
    """The same table as Markdown (for the README)."""
    budget = doc["budget"]
    lines = ["| learner | noise | success | median trials | worst trials | median wall s | "
             "own success | own median | own worst |", "|---|---|---|---|---|---|---|---|---|"]
    for e in doc["learners"].values():
        est = e["estimate"]
        wall = "-" if e["median_wall_s"] is None else f"{e['median_wall_s']:.2f}"
        lines.append(f"| {e['learner']} | {e['noise']} | {e['success_rate']:.0%} | "
                     f"{_count(e['median_trials'], budget)} | {_count(e['worst_trials'], budget)}"
                     f" | {wall} | {est['success_rate']:.0%} | "
                     f"{_count(est['median_trials'], budget)} | "
                     f"{_count(est['worst_trials'], budget)} |")
    return "\n".join(lines)


def _count(value: float | None, budget: int) -> str:
    if value is None:
        return f"> {budget}"
    return f"{value:g}"


def plot_errors(doc: dict, path: Path) -> None:
    """Error norm sum(|e| / tolerance) against trial, a line per run, one colour a learner
    (median over the runs still going in bold), a dot where a trial caught and held; one panel
    per noise setting. Reads the compare.json document only."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    settings = doc["noise"]
    fig, axes = plt.subplots(1, len(settings), figsize=(6.5 * len(settings), 4.2),
                             squeeze=False, sharey=True)
    learners = list(dict.fromkeys(r["learner"] for r in doc["runs"]))
    colours = plt.get_cmap("tab10")
    for ax, setting in zip(axes[0], settings, strict=True):
        for k, name in enumerate(learners):
            runs = [r for r in doc["runs"] if r["learner"] == name and r["noise"] == setting]
            colour = colours(k % 10)
            for run in runs:
                y = np.array([np.nan if v is None else v for v in run["error_norm"]], float)
                x = np.arange(1, y.size + 1)
                ax.plot(x, y, color=colour, alpha=0.3, lw=0.8)
                held = np.array(run["held"], bool)
                ax.plot(x[held], y[held], "o", color=colour, ms=3, alpha=0.7)
            longest = max((len(r["error_norm"]) for r in runs), default=0)
            median = [_median([r["error_norm"][i] for r in runs if len(r["error_norm"]) > i])
                      for i in range(longest)]
            ax.plot(np.arange(1, longest + 1), median, color=colour, lw=2, label=name)
        ax.set_title(f"tracker noise {setting}")
        ax.set_xlabel("trial")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("error norm: sum of |e| / tolerance")
    axes[0][-1].legend(title="learner (dots: held catch)", fontsize=8)
    fig.suptitle(f"{doc['scenario']}: error against trials, seeds 0..{len(doc['seeds']) - 1}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _median(values: list[float | None]) -> float:
    finite = sorted(v for v in values if v is not None)
    if not finite:
        return float("nan")
    mid = len(finite) // 2
    return finite[mid] if len(finite) % 2 else 0.5 * (finite[mid - 1] + finite[mid])
