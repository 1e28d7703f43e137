"""A learn run: a learner driving trials, with results written as they come.

trials.jsonl gets a line per trial, flushed as it ends; result.json and learned.yaml are
written atomically at the end. The trials of a step can run in parallel (`workers`): the
trial at index i always has the tracker seed `trial_seed(seed, i)`, and only the trials a
serial run would make are recorded, so the records equal a serial run's. A killed run is
continued with `resume`: its recorded trials are fed back to the learner, which proposes the
same points again (checked), and the run goes on from there.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from brachi.config.errors import ConfigError
from brachi.config.errors import Problem as ConfigProblem
from brachi.config.models import BehaviourTree, Scenario
from brachi.learning import make_learner
from brachi.learning.base import Point, Problem
from brachi.learning.loop import drive
from brachi.run_folder import TRIALS, RunFolder, recorded_trials
from brachi.trial import TrialResult, TrialRunner, trial_coefficients

__all__ = ["LearnResult", "OnTrial", "default_budget", "learn", "problem_of", "recorded_trials",
           "succeeded", "trial_seed", "write_results"]

OnTrial = Callable[[int, int, TrialResult], None]


@dataclass
class LearnResult:
    success: bool
    steps: int
    n_trials: int
    coefficients: dict[str, float]
    trials: list[dict] = field(default_factory=list)
    message: str = ""
    notes: list[str] = field(default_factory=list)
    wall_time: float = 0.0
    learner: str = "newton"
    first_success: int | None = None  # index of the first trial of any role that succeeded
    trial_wall: list[float] = field(default_factory=list)  # s since the start, per trial
    best: TrialResult | None = None  # the last trial of role "current"


def trial_seed(seed: int, index: int) -> int:
    """The tracker-noise seed of trial `index` of a run seeded with `seed`."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def succeeded(scenario: Scenario, trial: TrialResult) -> bool:
    """The success rule: a held catch (and, if asked, every index within tolerance)."""
    if not trial.success:
        return False
    if scenario.learning.success == "catch_and_tolerance":
        return all(trial.within_tolerance.values())
    return True


def learn(scenario: Scenario, tree: BehaviourTree, out: Path | None = None,
          on_trial: OnTrial | None = None, runner: TrialRunner | None = None,
          learner: str | None = None, max_trials: int | None = None,
          meta: dict | None = None, workers: int = 1,
          resume: Sequence[dict] | None = None) -> LearnResult:
    """Learn the scenario's coefficients with `learner` (default: learning.learner).

    The run ends at the first held catch of a point the learner puts forward as its estimate
    (role "current"), after `max_trials` trials (default: the trials the paper's rule takes in
    learning.max_steps steps, `default_budget`), or when the learner stops. Writes
    trials.jsonl (a line per trial, flushed), then result.json and learned.yaml into `out`
    when given; `meta` (run metadata) goes into result.json as is.

    workers: trial runners at once, this process's included (see `brachi.learning.pool`); a
    given `runner` runs every trial here. resume: the trials a killed run recorded
    (`recorded_trials`): they are not run again but fed to the learner, each checked against
    the point the learner proposes (ConfigError on a mismatch); trials.jsonl in `out` keeps
    them and gets the new ones appended.
    """
    spec = scenario.learning
    name = learner or spec.learner
    names = list(spec.coefficients)
    start = (runner.coefficients() if runner is not None
             else trial_coefficients(scenario, tree))
    problem = problem_of(scenario, np.array([start[n] for n in names], float), names)
    agent = make_learner(name, problem)
    budget = default_budget(scenario) if max_trials is None else max_trials
    recorded = list(resume or ())
    trials: list[dict] = []
    last_current: list[TrialResult] = []
    t_start = time.perf_counter()
    pool = None
    if runner is None and workers > 1:
        from brachi.learning.pool import TrialPool

        pool = TrialPool(scenario, tree, workers)
        runner = pool.runner
    runner = runner or TrialRunner(scenario, tree)
    log = None
    if out is not None:
        folder = RunFolder(out)
        folder.write_resolved_config(scenario, tree)  # what `brachi report` reads
        log = folder.open_trials(recorded)

    def values(point: Point) -> dict[str, float]:
        return dict(zip(names, point.x.tolist(), strict=True))

    def prefetch(jobs: Sequence[tuple[int, Point]]) -> None:
        pool.start([(i, values(point), trial_seed(scenario.seed, i)) for i, point in jobs
                    if i >= len(recorded)])

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        role = point.role if point.coefficient is None else f"probe {names[point.coefficient]}"
        if index < len(recorded):
            entry = recorded[index]
            _check_recorded(entry, index, step, role, trial_coefficients(
                scenario, tree, values(point)), out)
            res = TrialResult.from_summary(entry)
        else:
            res = (pool.result(index) if pool is not None else
                   runner.run(values(point), seed=trial_seed(scenario.seed, index)))
            entry = {"index": index, "step": step, "role": role, **res.summary()}
            if log is not None:
                log.write(json.dumps(entry) + "\n")
                log.flush()
        trials.append(entry)
        if point.role == "current":
            last_current[:] = [res]
        if on_trial is not None:
            on_trial(step, index, res)
        return np.array(list(res.performance.values()), float), succeeded(scenario, res)

    try:
        outcome = drive(agent, evaluate, budget, prefetch if pool is not None else None)
    finally:
        if log is not None:
            log.close()
        if pool is not None:
            pool.close()
    if len(recorded) > len(trials):
        raise ConfigError([ConfigProblem(
            str(out / TRIALS if out else TRIALS), len(trials) + 1, 1, "",
            f"the run ends after {len(trials)} trials but {len(recorded)} are recorded: "
            "was it made with other settings?")])
    result = LearnResult(
        success=outcome.success, steps=outcome.steps, n_trials=len(trials),
        coefficients=dict(zip(names, outcome.estimate.tolist(), strict=True)), trials=trials,
        message=outcome.message, notes=list(agent.notes),
        wall_time=time.perf_counter() - t_start, learner=name,
        first_success=outcome.first_success, trial_wall=outcome.wall,
        best=last_current[0] if last_current else None)
    if out is not None:
        write_results(out, scenario, result, meta)
    return result


def default_budget(scenario: Scenario) -> int:
    """Trials the paper's rule runs in learning.max_steps steps: n a step, the last step's
    current point alone."""
    return (scenario.learning.max_steps - 1) * len(scenario.learning.coefficients) + 1


def problem_of(scenario: Scenario, start: np.ndarray, names: Sequence[str] = ()) -> Problem:
    """The learner's view of a scenario: p*, tolerances, alpha, bounds, max change, seed."""
    spec = scenario.learning
    return Problem(
        start=start,
        target=np.array([s.target for s in scenario.indices.values()], float),
        tolerance=np.array([s.tolerance for s in scenario.indices.values()], float),
        alpha=spec.alpha, bounds=(float(spec.bounds[0]), float(spec.bounds[1])),
        max_change=spec.max_change, seed=scenario.seed, names=tuple(names))


def _check_recorded(entry: dict, index: int, step: int, role: str,
                    coefficients: dict[str, float], out: Path | None) -> None:
    """A recorded trial must be the one the learner asks for now, to the last bit."""
    mine = {"step": step, "role": role, "coefficients": coefficients}
    for key, value in mine.items():
        if entry.get(key) != value:
            where = str(out / TRIALS if out else TRIALS)
            raise ConfigError([ConfigProblem(
                where, index + 1, 1, key,
                f"trial {index} was recorded with {key} {entry.get(key)!r}, but resuming "
                f"the run asks for {value!r}: the scenario, the learner or brachi changed "
                "since the run started")])


def write_results(out: Path, scenario: Scenario, result: LearnResult,
                  meta: dict | None = None) -> None:
    """result.json (with `meta` under "meta" when given) and learned.yaml, each written
    atomically."""
    best = result.trials[-1] if result.trials else {}
    doc = {
        "scenario": scenario.name,
        "learner": result.learner,
        "success": result.success,
        "message": result.message,
        "notes": result.notes,
        "rail_events": len(result.notes),
        "steps": result.steps,
        "n_trials": result.n_trials,
        "first_success": result.first_success,
        "coefficients": result.coefficients,
        "caught": bool(best.get("caught", False)),
        "held": bool(best.get("held", False)),
        "bar_to_bar": best.get("bar_to_bar"),
        "seed": scenario.seed,
        **({"meta": meta} if meta is not None else {}),
        "wall_time": result.wall_time,
        "trials": result.trials,
    }
    folder = RunFolder(out)
    folder.write_result(doc)
    folder.write_learned({"scenario": scenario.name, "success": result.success,
                          "coefficients": result.coefficients})
