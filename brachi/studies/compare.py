"""Learners against each other on one scenario: seeds x noise settings, in parallel.

Each run is `brachi.learning.session.learn` with one learner, scenario.seed = k (the seed of the
tracker noise of every trial) and the tracker noise on (NOISE m unless the scenario sets its
own) or off. A run goes on to the learner's own success (a held catch at a point it puts
forward, as `brachi learn` does) or the trial budget, and records the first trial of any role
that caught and held: "trials to success" counts to that trial.

Runs go to a process pool; each worker builds one TrialRunner per scenario variant and
reuses it. Trials are deterministic, so the records equal a serial run's except wall times.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from brachi.config.models import BehaviourTree, Scenario

NOISE = 0.002  # m, tracker noise of the "on" setting when the scenario sets none
NOISE_SETTINGS = {"on": (True,), "off": (False,), "both": (True, False)}

_runners: dict[str, object] = {}


def variant(scenario: Scenario, seed: int, noise: bool) -> Scenario:
    """The scenario of one run: its seed, and the tracker noise on or off."""
    level = (scenario.tracker.noise or NOISE) if noise else 0.0
    tracker = scenario.tracker.model_copy(update={"noise": level})
    return scenario.model_copy(update={"seed": seed, "tracker": tracker})


def run_one(scenario: Scenario, tree: BehaviourTree, learner: str, seed: int, noise: bool,
            budget: int) -> dict:
    """One learn run, as a JSON-ready record (see `compare`)."""
    from brachi.learning.session import learn
    from brachi.trial import TrialRunner

    spec = variant(scenario, seed, noise)
    key = spec.model_copy(update={"seed": 0}).model_dump_json() + tree.model_dump_json()
    runner = _runners.get(key)
    if runner is None:
        runner = _runners[key] = TrialRunner(spec, tree)
    result = learn(spec, tree, None, runner=runner, learner=learner, max_trials=budget)
    first = result.first_success
    tol = np.array([s.tolerance for s in spec.indices.values()])
    norms = [float(np.sum(np.abs(list(t["error"].values())) / tol)) for t in result.trials]
    return {
        "learner": learner,
        "noise": "on" if noise else "off",
        "tracker_noise": spec.tracker.noise,
        "seed": seed,
        "success": first is not None,
        "trials": None if first is None else first + 1,
        "wall_s": None if first is None else result.trial_wall[first],
        "estimate_success": result.success,
        "estimate_trials": result.n_trials if result.success else None,
        "n_trials": result.n_trials,
        "total_wall_s": result.wall_time,
        "error_norm": [x if math.isfinite(x) else None for x in norms],
        "held": [bool(t["caught"] and t["held"]) for t in result.trials],
        "roles": [t["role"] for t in result.trials],
        "coefficients": result.coefficients,
        "message": result.message,
        "notes": result.notes,
    }


def _run_job(job: tuple) -> dict:
    return run_one(*job)


def compare(scenario: Scenario, tree: BehaviourTree, learners: Sequence[str], seeds: int,
            noise: str = "on", budget: int = 60, workers: int = 2,
            on_run: Callable[[dict], None] | None = None) -> dict:
    """Run every learner for seeds 0..seeds-1 under each noise setting; the compare.json doc.

    `learners` in the doc: one entry per learner and noise setting, keyed by the learner's
    name when one noise setting ran, by "NAME/noise-on" and "NAME/noise-off" when both did.
    `runs`: every run's record, in the order learner, noise setting, seed. `on_run` is called
    with each record as it finishes.
    """
    settings = NOISE_SETTINGS[noise]
    jobs = [(scenario, tree, name, seed, on, budget)
            for name in learners for on in settings for seed in range(seeds)]
    runs: list[dict | None] = [None] * len(jobs)
    if workers > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=min(workers, len(jobs)),
                                 mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(_run_job, job): i for i, job in enumerate(jobs)}
            for future in as_completed(futures):
                runs[futures[future]] = record = future.result()
                if on_run is not None:
                    on_run(record)
    else:
        for i, job in enumerate(jobs):
            runs[i] = record = _run_job(job)
            if on_run is not None:
                on_run(record)
    table: dict[str, dict] = {}
    for name in learners:
        for on in settings:
            label = "on" if on else "off"
            key = name if len(settings) == 1 else f"{name}/noise-{label}"
            mine = [r for r in runs if r["learner"] == name and r["noise"] == label]
            table[key] = {"learner": name, "noise": label, **summarise(mine)}
    return {
        "scenario": scenario.name,
        "budget": budget,
        "seeds": list(range(seeds)),
        "noise": [("on" if on else "off") for on in settings],
        "tracker_noise_on": scenario.tracker.noise or NOISE,
        "learners": table,
        "runs": runs,
    }


def summarise(runs: Iterable[dict]) -> dict:
    """success_rate, median_trials, worst_trials, median_wall_s over runs (to the first held
    catch of any trial), and the same counted at the learner's own estimate.

    A run without success counts as infinitely many trials: a median or worst that is
    infinite is None (more than the budget).
    """
    runs = list(runs)
    return {
        "runs": len(runs),
        "success_rate": _rate(r["success"] for r in runs),
        "median_trials": _stat(statistics.median, (r["trials"] for r in runs)),
        "worst_trials": _stat(max, (r["trials"] for r in runs)),
        "median_wall_s": _stat(statistics.median, (r["wall_s"] for r in runs)),
        "estimate": {
            "success_rate": _rate(r["estimate_success"] for r in runs),
            "median_trials": _stat(statistics.median, (r["estimate_trials"] for r in runs)),
            "worst_trials": _stat(max, (r["estimate_trials"] for r in runs)),
        },
    }


def _rate(flags: Iterable[bool]) -> float:
    flags = list(flags)
    return sum(flags) / len(flags) if flags else 0.0


def _stat(fn: Callable[[list[float]], float], values: Iterable[float | None]) -> float | None:
    vals = [math.inf if v is None else float(v) for v in values]
    if not vals:
        return None
    out = fn(vals)
    return None if math.isinf(out) else out


def compare_job(scenario_file: Path, learners: Sequence[str], seeds: int, noise: str = "on",
                budget: int = 60, workers: int = 2, out: Path | None = None,
                overrides: Sequence[str] = (),
                on_run: Callable[[dict], None] | None = None) -> tuple[Path, dict]:
    """`compare` on a scenario file, written to OUT (default runs/compare-NAME-TIME, which
    must be empty): compare.json and compare.png. Returns the folder and the document."""
    from brachi.config import load_scenario
    from brachi.run_folder import fresh_folder, write_json

    spec, tree = load_scenario(scenario_file, overrides)
    folder = fresh_folder(out, spec.name, prefix="compare-")
    folder.mkdir(parents=True, exist_ok=True)
    doc = compare(spec, tree, learners, seeds, noise, budget, workers, on_run=on_run)
    write_json(folder / "compare.json", doc)
    plot_errors(doc, folder / "compare.png")
    return folder, doc


def markdown_table(doc: dict) -> str:
    """The same table as Markdown (for the README)."""
    budget = doc["budget"]
    lines = ["| learner | noise | success | median trials | worst trials | median wall s | "
             "own success | own median | own worst |", "|---|---|---|---|---|---|---|---|---|"]
    for e in doc["learners"].values():
        est = e["estimate"]
        wall = "-" if e["median_wall_s"] is None else f"{e['median_wall_s']:.2f}"
        lines.append(f"| {e['learner']} | {e['noise']} | {e['success_rate']:.0%} | "
                     f"{count(e['median_trials'], budget)} | {count(e['worst_trials'], budget)}"
                     f" | {wall} | {est['success_rate']:.0%} | "
                     f"{count(est['median_trials'], budget)} | "
                     f"{count(est['worst_trials'], budget)} |")
    return "\n".join(lines)


def count(value: float | None, budget: int) -> str:
    """Trials as shown: the number, or "> budget" for none within it."""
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
