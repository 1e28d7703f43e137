"""Learners against each other on one scenario: seeds x noise settings, in parallel.

Each run is `brachi.learning.session.learn` with one learner, scenario.seed = k (the seed of the
tracker noise of every trial) and the tracker noise on (NOISE m unless the scenario sets its
own) or off. A run goes on to the learner's own success (a trial at a point it puts forward
that meets the scenario's success rule, as `brachi learn` does) or the trial budget, and
records the first trial of any role that met the rule: "trials to success" counts to that
trial. Whatever the rule, each run also records its trials to tolerance (the first held catch
with every index within its tolerance) and its misses after its first held catch.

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

from brachi.config import ConfigError, Problem, load_scenario
from brachi.config.loader import SET
from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.trial import TrialRunner
from brachi.learning import require_learners
from brachi.learning.session import learn
from brachi.runs import fresh_folder, write_json
from brachi.views.compare import count, misses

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
    spec = variant(scenario, seed, noise)
    key = spec.model_copy(update={"seed": 0}).model_dump_json() + tree.model_dump_json()
    runner = _runners.get(key)
    if runner is None:
        runner = _runners[key] = TrialRunner(spec, tree)
    result = learn(spec, tree, None, runner=runner, learner=learner, max_trials=budget)
    first = result.first_success
    tol = np.array([s.tolerance for s in spec.indices.values()])
    norms = [float(np.sum(np.abs(list(t["error"].values())) / tol)) for t in result.trials]
    held = [bool(t["caught"] and t["held"]) for t in result.trials]
    within = [all(t["within_tolerance"].values()) for t in result.trials]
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
        "error_norm": [_finite(x) for x in norms],
        "held": held,
        "roles": [t["role"] for t in result.trials],
        "cost": [_finite(t["cost"]) for t in result.trials],
        "within_tolerance": within,
        "trials_to_tolerance": trials_to_tolerance(held, within),
        "misses_after_first_catch": misses_after_first_catch(held),
        "coefficients": result.coefficients,
        "message": result.message,
        "notes": result.notes,
    }


def _finite(x: float | None) -> float | None:
    """x, or None (JSON null) when it is missing or not finite."""
    return float(x) if x is not None and math.isfinite(x) else None


def trials_to_tolerance(held: Sequence[bool], within: Sequence[bool]) -> int | None:
    """The 1-based number of the first trial that was a held catch with every index within its
    tolerance (the rule `success: catch_and_tolerance`); None when no trial was."""
    return next((i + 1 for i, (h, w) in enumerate(zip(held, within, strict=True)) if h and w),
                None)


def misses_after_first_catch(held: Sequence[bool]) -> int | None:
    """The trials after the first held catch (any role) that were not held catches; None when
    no trial caught and held."""
    if True not in held:
        return None
    first = list(held).index(True)
    return sum(not h for h in held[first + 1:])


def _run_job(job: tuple) -> dict:
    return run_one(*job)


SLOW_FIRST = ("bo", "cma")  # the longest runs: bo fits a Gaussian process every trial


def _longest_first(jobs: Sequence[tuple]) -> list[int]:
    """The jobs' indices with the slow learners' runs first, so that a pool does not end
    waiting on one of them (each record keeps its place: the doc does not change)."""
    def rank(i: int) -> int:
        learner = jobs[i][2]
        return SLOW_FIRST.index(learner) if learner in SLOW_FIRST else len(SLOW_FIRST)
    return sorted(range(len(jobs)), key=rank)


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
            futures = {pool.submit(_run_job, jobs[i]): i for i in _longest_first(jobs)}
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
    """success_rate, median_trials, worst_trials, median_wall_s over runs (to the first success
    of any trial), and the same counted at the learner's own estimate; trials_to_tolerance,
    the median of the runs' trials to a held catch within tolerance; and
    median_misses_after_first_catch, over the runs that had a held catch (None if none did).

    A run without success (or that never reached tolerance) counts as infinitely many trials:
    a median or worst that is infinite is None (more than the budget). The last two are
    computed from each record's per-trial `held` and `within_tolerance`.
    """
    runs = list(runs)
    misses = [m for m in (misses_after_first_catch(r["held"]) for r in runs) if m is not None]
    return {
        "runs": len(runs),
        "success_rate": _rate(r["success"] for r in runs),
        "median_trials": _stat(statistics.median, (r["trials"] for r in runs)),
        "worst_trials": _stat(max, (r["trials"] for r in runs)),
        "median_wall_s": _stat(statistics.median, (r["wall_s"] for r in runs)),
        "trials_to_tolerance": _stat(statistics.median, (
            trials_to_tolerance(r["held"], r["within_tolerance"]) for r in runs)),
        "median_misses_after_first_catch": statistics.median(misses) if misses else None,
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
    _check_overrides(overrides)
    spec, tree = load_scenario(scenario_file, overrides)
    require_learners(learners)
    folder = fresh_folder(out, spec.name, prefix="compare-")
    folder.mkdir(parents=True, exist_ok=True)
    doc = compare(spec, tree, learners, seeds, noise, budget, workers, on_run=on_run)
    write_json(folder / "compare.json", doc)
    plot_costs(doc, folder / "compare.png")
    return folder, doc


IGNORED = {"seed": "each run takes its seed, 0..K-1 (--seeds K)",
           "learning.learner": "each run takes its learner from --learners"}


def _check_overrides(overrides: Sequence[str]) -> None:
    """ConfigError at each --set of a value every run replaces (the seed, the learner)."""
    problems = [Problem(SET, n, 1, key, f"{IGNORED[key]}: the override would be ignored")
                for n, text in enumerate(overrides, start=1)
                if (key := text.partition("=")[0].strip()) in IGNORED]
    if problems:
        raise ConfigError(problems)


def markdown_table(doc: dict) -> str:
    """The same table as Markdown (for the README)."""
    budget = doc["budget"]
    lines = ["| learner | noise | success | median trials | worst trials | median wall s | "
             "own success | own median | own worst | to tolerance | misses after catch |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in doc["learners"].values():
        est = e["estimate"]
        wall = "-" if e["median_wall_s"] is None else f"{e['median_wall_s']:.2f}"
        lines.append(f"| {e['learner']} | {e['noise']} | {e['success_rate']:.0%} | "
                     f"{count(e['median_trials'], budget)} | {count(e['worst_trials'], budget)}"
                     f" | {wall} | {est['success_rate']:.0%} | "
                     f"{count(est['median_trials'], budget)} | "
                     f"{count(est['worst_trials'], budget)} | "
                     f"{count(e['trials_to_tolerance'], budget)} | "
                     f"{misses(e['median_misses_after_first_catch'])} |")
    return "\n".join(lines)


def plot_costs(doc: dict, path: Path) -> None:
    """Cost sqrt(mean((e_i / tol_i)^2)) against trial on a log axis, a colour per learner: the
    median over the seeds still running at that trial in bold, their 25-75 % range shaded;
    a line at cost 1 (every index one tolerance off); one panel per noise setting. Reads the
    compare.json document only (each run's `cost`); writes a PNG."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    from brachi.report.plotting import png_bytes

    settings = doc["noise"]
    fig = Figure(figsize=(6.5 * len(settings), 4.2), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(settings), squeeze=False, sharey=True)[0]
    learners = list(dict.fromkeys(r["learner"] for r in doc["runs"]))
    for ax, setting in zip(axes, settings, strict=True):
        for k, name in enumerate(learners):
            runs = [r for r in doc["runs"] if r["learner"] == name and r["noise"] == setting]
            x, low, mid, high = cost_spread(runs)
            if x.size:
                ax.fill_between(x, low, high, color=f"C{k % 10}", alpha=0.2, lw=0)
                ax.plot(x, mid, color=f"C{k % 10}", lw=2, label=name)
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_yscale("log")
        ax.set_title(f"tracker noise {setting}")
        ax.set_xlabel("trial")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("cost: sqrt(mean of (e / tolerance)²)")
    axes[-1].legend(title="learner: median, 25-75 % shaded", fontsize=8)
    fig.suptitle(f"{doc['scenario']}: cost against trials, seeds 0..{len(doc['seeds']) - 1}\n"
                 "(over the runs still going; dashed: cost 1)")
    Path(path).write_bytes(png_bytes(fig))


def cost_spread(runs: Sequence[dict]) -> tuple[np.ndarray, ...]:
    """Trial numbers 1..longest run, and per trial the 25th, 50th and 75th percentile of the
    finite costs of the runs that got that far (NaN where none is finite)."""
    longest = max((len(r["cost"]) for r in runs), default=0)
    stats = np.full((3, longest), np.nan)
    for i in range(longest):
        vals = [r["cost"][i] for r in runs if len(r["cost"]) > i and r["cost"][i] is not None]
        if vals:
            stats[:, i] = np.percentile(vals, [25, 50, 75])
    return (np.arange(1, longest + 1), *stats)
