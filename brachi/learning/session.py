"""A learn run: a learner driving trials, each trial's record kept as it comes.

Each trial's record goes to a `TrialLog` as it ends (a run folder's trials.jsonl, flushed:
`brachi.runs.folder.RunFolder.trial_log`); `result_record` and `learned_record` are the data
of result.json and learned.yaml at the end. Learning writes no file itself. The trials of a
step can run in parallel (`workers`): the trial at index i always has the tracker seed
`trial_seed(seed, i)`, and only the trials a serial run would make are recorded, so the
records equal a serial run's. A killed run is
continued with `resume`: its recorded trials are fed back to the learner, which proposes the
same points again (checked), and the run goes on from there.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from brachi.config.errors import ConfigError
from brachi.config.errors import Problem as ConfigProblem
from brachi.config.models import BehaviourTree, Scenario
from brachi.config.tree import timing_range
from brachi.control import resolve_coefficients
from brachi.engine.situation import Situation
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.learning import make_learner, pool
from brachi.learning.base import Point, Problem
from brachi.learning.loop import drive
from brachi.learning.skills import prediction_record
from brachi.measure.targets import first_move, resolved
from brachi.runs.records import (
    LearnedFile,
    LearnedMove,
    ResultFile,
    fields_of,
    fingerprint,
    other_run,
)

__all__ = ["LearnResult", "OnTrial", "TrialLog", "default_budget", "learn", "learned_record",
           "problem_of", "result_record", "succeeded", "trial_seed"]

OnTrial = Callable[[int, int, TrialResult], None]


class TrialLog(Protocol):
    """Where a learn run's trial records go as they come. `open(recorded)` once, before the
    first new record (resuming: after every recorded trial was found to be the one the
    learner asks for), `write(entry)` each record, `close()` at the end; `name` is where
    problems with the records are reported (a file name)."""

    name: str

    def open(self, recorded: Sequence[dict]) -> None: ...

    def write(self, entry: dict) -> None: ...

    def close(self) -> None: ...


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
    jacobian: np.ndarray | None = None  # W as the learner last had it, if it keeps one
    fingerprint: str = ""  # the run's configuration, stamped on its records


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


def learn(scenario: Scenario, tree: BehaviourTree, log: TrialLog | None = None,
          on_trial: OnTrial | None = None, runner: TrialRunner | None = None,
          learner: str | None = None, max_trials: int | None = None,
          workers: int = 1,
          resume: Sequence[dict] | None = None,
          jacobian: np.ndarray | None = None, any_role: bool = False,
          stamp: str | None = None, initial: dict[str, float] | None = None) -> LearnResult:
    """Learn the scenario's coefficients with `learner` (default: learning.learner).

    The run ends at the first held catch of a point the learner puts forward as its estimate
    (role "current"), after `max_trials` trials (default: the trials the paper's rule takes in
    learning.max_steps steps, `default_budget`), or when the learner stops. Each trial's
    record goes to `log` (see `TrialLog`) when one is given.

    workers: trial runners at once, this thread's included (see `brachi.learning.pool`); a
    given `runner` runs every trial here. resume: the trials a killed run recorded
    (`RunFolder.read_trials`): they are not run again but fed to the learner, each checked
    against the point the learner proposes (ConfigError on a mismatch); `log` is opened with
    them and gets the new ones. jacobian: a W measured before (`Problem.jacobian`).
    any_role: the first held catch of any trial (a probe's too) ends the run. stamp: the
    fingerprint every record carries (`brachi.runs.records.fingerprint`; default the
    scenario's and the tree's): a recorded trial of another is refused. initial: values the
    learned coefficients start from instead of the scenario's (a skills' prediction).
    """
    stamp = stamp or fingerprint(scenario, tree)  # of the scenario as written, its tables too
    scenario = first_move(scenario)  # p* for its move's gap and rise (brachi.measure.targets)
    spec = scenario.learning
    name = learner or spec.learner
    names = list(spec.coefficients)
    start = (runner.coefficients(initial) if runner is not None
             else resolve_coefficients(scenario, tree, initial))
    problem = problem_of(scenario, np.array([start[n] for n in names], float), names,
                         jacobian, name, tree)
    agent = make_learner(name, problem)
    budget = default_budget(scenario) if max_trials is None else max_trials
    t_start = time.perf_counter()
    trials = _Trials(scenario, tree, names, list(resume or ()), log, on_trial, stamp)
    trials.warm = name == "warm"
    trials.start(runner, workers)
    try:
        outcome = drive(agent, trials.evaluate, budget,
                        trials.prefetch if trials.pool is not None else None, any_role,
                        spent=lambda within: _spent(within, trials.trials,
                                                    scenario.learning.success))
    finally:
        trials.close()
    trials.check_all_replayed()
    trials.open_log()  # a resumed run that needed no new trial: its log without a cut line
    trials.close()
    return LearnResult(
        success=outcome.success, steps=outcome.steps, n_trials=len(trials.trials),
        coefficients=dict(zip(names, outcome.estimate.tolist(), strict=True)),
        trials=trials.trials, message=outcome.message, notes=list(agent.notes),
        wall_time=time.perf_counter() - t_start, learner=name,
        first_success=outcome.first_success, trial_wall=outcome.wall,
        best=trials.last_current, jacobian=getattr(agent, "W", None), fingerprint=stamp)


def _spent(within: str, trials: list[dict], rule: str) -> str:
    """Why the budget ran out: no held catch, or held catches that were no success (outside
    an index's tolerance, or probes: success counts current points)."""
    held = [t for t in trials if t.get("held")]
    good = [t for t in held if rule != "catch_and_tolerance"
            or all(t.get("within_tolerance", {}).values())]
    if not held:
        return f"no held catch {within}"
    within = within.replace("within ", "in ", 1)
    if not good:
        return (f"no held catch with every index within its tolerance {within} "
                f"({len(held)} held catch{'' if len(held) == 1 else 'es'} outside it)")
    return (f"no held catch of a current point {within} ({len(good)} of probes, which "
            "do not count)")


class _Trials:
    """The trial function `drive` calls: runs (or, resuming, replays) trial `index`, records
    it in trials.jsonl and `trials`, and tells `on_trial`."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree, names: list[str],
                 recorded: list[dict], log: TrialLog | None, on_trial: OnTrial | None,
                 stamp: str) -> None:
        self.scenario, self.tree, self.names, self.stamp = scenario, tree, names, stamp
        self.warm = False  # the learner starts from the skills' prediction
        self.recorded, self.sink, self.on_trial = recorded, log, on_trial
        self.trials: list[dict] = []
        self.last_current: TrialResult | None = None
        self.pool = None
        self.runner: TrialRunner | None = None
        self.log: TrialLog | None = None  # the sink once opened

    def start(self, runner: TrialRunner | None, workers: int) -> None:
        """The runner (a pool of them with `workers` > 1 and none given) and trials.jsonl."""
        if runner is None and workers > 1:
            self.pool = pool.TrialPool(self.scenario, self.tree, workers)
            runner = self.pool.runner
        self.runner = runner or TrialRunner(self.scenario, self.tree)
        if not self.recorded:
            self.open_log()

    def open_log(self) -> None:
        """The log, opened once; resuming, only once every recorded trial was found to be the
        one the learner asks for (a refused resume changes nothing)."""
        if self.sink is not None and self.log is None:
            self.sink.open(self.recorded)
            self.log = self.sink

    def close(self) -> None:
        if self.log is not None:
            self.log.close()
        if self.pool is not None:
            self.pool.close()
            self.pool = None

    @property
    def log_name(self) -> str:
        return self.sink.name if self.sink is not None else "trials.jsonl"

    def values(self, point: Point) -> dict[str, float]:
        return dict(zip(self.names, point.x.tolist(), strict=True))

    def prefetch(self, jobs: Sequence[tuple[int, Point]]) -> None:
        self.pool.start([(i, self.values(point), trial_seed(self.scenario.seed, i))
                         for i, point in jobs if i >= len(self.recorded)])

    def evaluate(self, index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        role = (point.role if point.coefficient is None
                else f"probe {self.names[point.coefficient]}")
        if index < len(self.recorded):
            entry = self.recorded[index]
            _check_recorded(entry, index, step, role,  # every coefficient, as the runner has
                            self.runner.coefficients(self.values(point)), self.log_name,
                            self.stamp)
            res = TrialResult.from_summary(entry)
        else:
            res = (self.pool.result(index) if self.pool is not None else
                   self.runner.run(self.values(point),
                                   seed=trial_seed(self.scenario.seed, index)))
            entry = {"index": index, "step": step, "role": role, "fingerprint": self.stamp,
                     **res.summary()}
            self.open_log()
            if self.log is not None:
                self.log.write(entry)
        self.trials.append(entry)
        if point.role == "current":
            self.last_current = res
        if self.on_trial is not None:
            self.on_trial(step, index, res)
        # which trials held, for a learner that keeps to them (catch_and_tolerance: damped's
        # branches) or that starts from a prediction (warm)
        told = self.scenario.learning.success == "catch_and_tolerance" or self.warm
        held = res.success if told else None
        return (np.array(list(res.performance.values()), float), succeeded(self.scenario, res),
                held)

    def check_all_replayed(self) -> None:
        """ConfigError when the run ended before every recorded trial was asked for."""
        if len(self.recorded) > len(self.trials):
            raise ConfigError([ConfigProblem(
                self.log_name, len(self.trials) + 1, 1, "",
                f"the run ends after {len(self.trials)} trials but {len(self.recorded)} are "
                "recorded: was it made with other settings?")])


def default_budget(scenario: Scenario) -> int:
    """Trials the paper's rule runs in learning.max_steps steps: n a step, the last step's
    current point alone."""
    return (scenario.learning.max_steps - 1) * len(scenario.learning.coefficients) + 1


def problem_of(scenario: Scenario, start: np.ndarray, names: Sequence[str] = (),
               jacobian: np.ndarray | None = None, learner: str | None = None,
               tree: BehaviourTree | None = None) -> Problem:
    """The learner's view of a scenario: p*, tolerances, alpha (`learner`'s own, if
    learning.alphas gives one), bounds, max change, seed. With the `tree`, a timing
    coefficient's bounds also keep it where it moves its onset (`timing_range`): beyond,
    the onset would stay clamped at its window's margin and the value say what it does not."""
    spec = scenario.learning
    low = np.full(start.size, float(spec.bounds[0]))
    high = np.full(start.size, float(spec.bounds[1]))
    for j, name in enumerate(names if tree is not None else ()):
        lo, hi = timing_range(tree, name)
        low[j], high[j] = max(low[j], lo), min(high[j], hi)
    return Problem(
        start=start,
        target=np.array([s.target for s in scenario.indices.values()], float),
        tolerance=np.array([s.tolerance for s in scenario.indices.values()], float),
        alpha=spec.alphas.get(learner or spec.learner, spec.alpha),
        bounds=(low, high),
        max_change=spec.max_change, seed=scenario.seed, names=tuple(names), jacobian=jacobian)


def _check_recorded(entry: dict, index: int, step: int, role: str,
                    coefficients: dict[str, float], where: str, stamp: str) -> None:
    """A recorded trial must be this run's (its fingerprint) and the one the learner asks
    for now, to the last bit."""
    if entry.get("fingerprint") != stamp:
        raise ConfigError([ConfigProblem(where, index + 1, 1, "fingerprint",
                                         other_run(f"trial {index}", entry.get("fingerprint"),
                                                   stamp))])
    mine = {"step": step, "role": role, "coefficients": coefficients}
    for key, value in mine.items():
        if entry.get(key) != value:
            raise ConfigError([ConfigProblem(
                where, index + 1, 1, key,
                f"trial {index} was recorded with {key} {entry.get(key)!r}, but resuming "
                f"the run asks for {value!r}: the scenario, the learner or brachi changed "
                "since the run started")])


def result_record(scenario: Scenario, result: LearnResult, meta: dict | None = None,
                  moves: Sequence[dict] | None = None, prediction: object = None) -> dict:
    """result.json's data (`brachi.runs.records.ResultFile`): the run's outcome, `meta` (run
    metadata) as is, every trial, the later moves' records when `moves` are given, and the
    skills' `prediction` the first move started from (`brachi.learning.skills.Prediction`)."""
    best = result.trials[-1] if result.trials else {}
    return fields_of(ResultFile, {
        "scenario": scenario.name, "fingerprint": result.fingerprint,
        "learner": result.learner, "success": result.success,
        "message": result.message, "notes": result.notes, "rail_events": len(result.notes),
        "steps": result.steps, "n_trials": result.n_trials,
        "first_success": result.first_success, "coefficients": result.coefficients,
        "caught": bool(best.get("caught", False)), "held": bool(best.get("held", False)),
        "bar_to_bar": best.get("bar_to_bar"), "seed": scenario.seed,
        "targets": resolved(first_move(scenario)),
        **({"meta": meta} if meta is not None else {}),
        "wall_time": result.wall_time, "situation": first_situation(scenario).record(),
        **({"prediction": prediction_record(prediction)} if prediction is not None else {}),
        "trials": result.trials,
        **({"moves": list(moves)} if moves is not None else {})})


def first_situation(scenario: Scenario) -> Situation:
    """The first move's situation: from rest (no swing state), to the target bar."""
    ladder = scenario.ladder
    (y0, z0), (y1, z1) = ladder.axes[ladder.start], ladder.axes[ladder.target]
    return Situation(round(y1 - y0, 9), round(z1 - z0, 9), scenario.robot.free_hand)


def learned_record(scenario: Scenario, result: LearnResult,
                   moves: Sequence[dict] | None = None) -> dict:
    """learned.yaml's data (`brachi.runs.records.LearnedFile`): the learned coefficients, and
    each later move's bars, hand and coefficients (learned or not) when `moves` are given."""
    later = [{k: m[k] for k in LearnedMove.model_fields} for m in moves or ()]
    return fields_of(LearnedFile, {
        "scenario": scenario.name, "fingerprint": result.fingerprint, "success": result.success,
        "coefficients": result.coefficients, **({"moves": later} if moves is not None else {})})
