"""Speed without changing a number: the trial engine's shortcuts give the plain loop's results,
and the trials of a step run in parallel give the serial run's records."""

from __future__ import annotations

import json
import math
import threading
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.control import desired_trajectories
from brachi.engine.trial import TrialRunner, tracked_steps
from brachi.jobs import learn_run
from brachi.learning import make_learner
from brachi.learning.loop import drive
from brachi.learning.pool import TrialPool
from brachi.learning.session import trial_seed
from brachi.measure.tracking import Record, sample
from brachi.sim.grip import NO_BAR
from brachi.sim.task import hang, update_grips

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
TIMINGS = {"wall_time", "trial_wall", "meta"}  # meta: creation time, git state


@pytest.fixture(scope="module")
def runner() -> TrialRunner:
    return TrialRunner(*load_scenario(OVERHAND, ["tracker.noise=0.002"]))


def plain_trial(r: TrialRunner, values: dict[str, float], seed: int) -> tuple[bool, dict]:
    """The trial loop without shortcuts: every step recorded, `update_grips` every step, the
    set-points written every step. Returns (caught, performance)."""
    model, data, grips = r.model, r.data, r.grips
    desired = desired_trajectories(r.tree, r.joints, r.coefficients(values), r.times)
    state = hang(model, data, grips, r.scenario, dict(zip(r.joints, desired[0], strict=True)))
    n = r.n_steps
    sites = np.empty((n + 1, len(r.site_ids), 3))
    com = np.empty((n + 1, 3))
    release = int(round(r.locomotion_start / r.dt))
    hold = int(round(r.scenario.trial.hold / r.dt))
    delay = int(round(r.scenario.grip.release_delay / r.dt))
    catch = rear = end = None
    last = n
    for i in range(n + 1):
        sites[i], com[i] = data.site_xpos[r.site_ids], data.subtree_com[r.torso]
        if i == n or (end is not None and i >= end):
            last = i
            break
        if i == release:
            grips.open(data, state, r.free, why="release")
        if i == rear and state.holding[r.support] != NO_BAR:
            grips.open(data, state, r.support, why="release")
        data.ctrl[:] = desired[i if catch is None else catch]
        mujoco.mj_step(model, data)
        if update_grips(model, data, grips, state) == r.free and catch is None and i >= release:
            catch = i + 1
            rear = catch + delay
            end = rear + hold
        if catch is None and i > release and all(b == NO_BAR for b in state.holding.values()):
            end = i + 1
        if catch is None and r.times[i] > r.window[1] + 0.1:
            end = i + 1
    time = r.times[:last + 1]
    record = Record(time=time, sites=dict(zip(r.markers, sites[:last + 1].transpose(1, 0, 2),
                                              strict=True)), com=com[:last + 1])
    track = sample(record, r.markers, rate=r.scenario.tracker.rate,
                   noise=r.scenario.tracker.noise, rng=np.random.default_rng(seed),
                   cog_model=r.cog, cutoff=r.scenario.tracker.filter)
    return catch is not None, {"track": track, "events": list(state.events), "last": last}


@pytest.mark.parametrize("learned", [False, True])  # the untuned trial misses, the learned
def test_the_engine_equals_the_plain_loop(runner: TrialRunner, learned_overhand,  # catches
                                          learned: bool) -> None:
    values = learned_overhand.coefficients if learned else {}
    fast = runner.run(values, seed=3, keep=True)
    caught, plain = plain_trial(runner, values, seed=3)
    assert fast.caught == caught == learned
    assert fast.events == plain["events"]
    assert len(fast.actual) == plain["last"] + 1
    assert fast.track.time.tolist() == plain["track"].time.tolist()
    for name, points in plain["track"].points.items():
        assert np.array_equal(fast.track.points[name], points), name


def test_tracked_steps_bracket_every_sample() -> None:
    times = np.arange(1001) * 0.002
    marks = tracked_steps(times, 60.0)
    t = np.arange(0, 121) / 60.0
    before = np.searchsorted(times, t, side="right") - 1
    assert marks[before].all() and marks[np.minimum(before + 1, 1000)].all()
    assert marks.sum() < 0.3 * times.size  # two of about eight steps a sample
    values = np.sin(7 * times)
    kept = np.flatnonzero(marks[:701])
    kept = np.append(kept[kept < 700], 700)  # a record that ends at step 700 keeps it
    short = t[t <= times[700]]
    assert np.array_equal(np.interp(short, times[kept], values[kept]),
                          np.interp(short, times[:701], values[:701]))


def test_a_pool_gives_the_serial_results_and_forgets_a_left_batch(runner: TrialRunner
                                                                  ) -> None:
    jobs = [(i, {"r6": 1.0 + 0.01 * i}, trial_seed(0, i)) for i in range(4)]
    serial = [runner.run(values, seed=seed).summary() for _, values, seed in jobs]
    with TrialPool(runner.scenario, runner.tree, 2) as pool:
        assert pool.wait_ready() and pool.workers == 2
        pool.start(jobs)
        assert pool.result(0).summary() == serial[0]
        pool.start(jobs[1:])  # a new batch while the worker may still run the old one's
        got = [pool.result(i).summary() for i, _, _ in jobs[1:]]
    assert got == serial[1:]


def test_prefetched_trials_past_a_success_are_not_kept() -> None:
    """The loop is told each batch first; a success at its current point ends the run there,
    whatever was computed ahead."""
    problem = _problem(3)
    told: list[list[int]] = []
    evaluated: list[int] = []

    def prefetch(jobs: list) -> None:
        told.append([i for i, _ in jobs])

    def evaluate(index: int, step: int, point: Any) -> tuple[np.ndarray, bool]:
        evaluated.append(index)
        return point.x * 2.0, step == 2 and point.role == "current"

    outcome = drive(make_learner("newton", problem), evaluate, 50, prefetch)
    assert told == [[0, 1, 2], [3, 4, 5]]
    assert evaluated == [0, 1, 2, 3] and outcome.success and outcome.n_trials == 4


def _problem(n: int):
    from brachi.learning.base import Problem

    return Problem(start=np.ones(n), target=np.full(n, 3.0), tolerance=np.ones(n))


def without_timings(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return value


class WarmPool(TrialPool):
    """A pool whose workers are ready before the first batch, so that they run trials."""

    made: list[TrialPool] = []

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        assert self.wait_ready()
        WarmPool.made.append(self)


@pytest.mark.slow
def test_one_and_two_workers_give_the_same_run(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("brachi.learning.pool.TrialPool", WarmPool)  # where learn takes it
    scenario, tree = load_scenario(OVERHAND, ["tracker.noise=0.002"])
    docs, logs = [], []
    for workers in (1, 2):
        out = tmp_path / f"w{workers}"
        result = learn_run(out, scenario, tree, workers=workers, meta={"workers": workers})
        # the same run either way, caught or not: success is not what this test is about
        assert result.n_trials > len(scenario.learning.coefficients)
        docs.append(json.loads((out / "result.json").read_text()))
        logs.append((out / "trials.jsonl").read_text())
    assert without_timings(docs[0]) == without_timings(docs[1])
    assert logs[0] == logs[1]
    # the worker ran some of the trials (how many depends on which of the two runners is the
    # quicker on the machine at hand)
    assert len(WarmPool.made) == 1 and WarmPool.made[0].by_workers >= 1


class _Runner:
    """A stand-in for TrialRunner: `clone()` gives the workers' runners, whose trials raise;
    the caller's first trial waits until a worker's has raised."""

    starts_warm = False
    failed = threading.Event()

    def __init__(self, fails: bool) -> None:
        self.fails, self.ran = fails, []

    def clone(self) -> _Runner:
        twin = _Runner(fails=True)
        _Runner.clones.append(twin)
        return twin

    def run(self, values: dict, seed: int) -> Any:
        self.ran.append(seed)
        if self.fails:
            _Runner.failed.set()
            raise RuntimeError("a worker's trial failed")
        assert _Runner.failed.wait(timeout=30)
        return ("here", seed)

    clones: list[_Runner] = []


def test_a_trial_that_fails_on_a_worker_runs_in_the_caller_once() -> None:
    caller = _Runner(fails=False)
    jobs = [(i, {}, 10 + i) for i in range(4)]
    with TrialPool(None, None, 2, runner=caller) as pool:
        pool.start(jobs)
        got = [pool.result(i) for i, _, _ in jobs]
    assert got == [("here", 10 + i) for i in range(4)] and pool.by_workers == 0
    worker = _Runner.clones[-1]
    assert worker.ran and len(worker.ran) == len(set(worker.ran))  # none tried twice there
    assert sorted(caller.ran) == [10, 11, 12, 13]  # the caller ran the failed one too


def _watched(runner: TrialRunner, started: threading.Event, results: list) -> None:
    """Make the workers' runners (clones of `runner`) tell when a trial starts and keep what
    each trial returned."""
    clone = runner.clone

    def watched_clone() -> TrialRunner:
        twin = clone()
        run = twin.run

        def run_and_tell(*args: Any, **kwargs: Any) -> Any:
            started.set()
            results.append(result := run(*args, **kwargs))
            results.append(twin.steps_reused)
            return result

        twin.run = run_and_tell
        return twin

    runner.clone = watched_clone


def test_a_worker_starts_from_the_callers_release_state_while_the_callers_trial_goes_on(
) -> None:
    scenario, tree = load_scenario(OVERHAND)
    runner, started, worker_results = TrialRunner(scenario, tree), threading.Event(), []
    _watched(runner, started, worker_results)
    jobs = [(0, {}, 0), (1, {"r6": 1.05}, 1)]
    with TrialPool(scenario, tree, 2, runner=runner) as pool:
        kept, seen = runner.on_prefix, []

        def hold_on() -> None:  # the caller's trial waits at its release for the worker's
            kept()
            seen.append(started.wait(timeout=60))

        runner.on_prefix = hold_on
        pool.start(jobs)
        got = [pool.result(k) for k, _, _ in jobs]
    assert seen == [True] and pool.by_workers == 1
    release = int(round(runner.locomotion_start / runner.dt))
    assert worker_results[1] == release  # the worker's trial began at the kept release state
    alone = TrialRunner(scenario, tree)
    assert [r.summary() for r in got] == [alone.run(v, seed=s).summary() for _, v, s in jobs]


def test_closing_the_pool_stops_a_workers_trial_nobody_needs() -> None:
    scenario, tree = load_scenario(OVERHAND)
    runner, started, worker_results = TrialRunner(scenario, tree), threading.Event(), []
    _watched(runner, started, worker_results)
    # the worker's trial swings differently from the start (r1: the leg swing before the
    # release), so it runs all its steps while the caller's goes on from its release
    jobs = [(0, {}, 0), (1, {"r1": 1.05}, 1)]
    pool = TrialPool(scenario, tree, 2, runner=runner)
    pool.start(jobs)
    first = pool.result(0)
    pool.close()
    assert first.failure is None and started.is_set()
    abandoned, reused = worker_results
    assert reused == 0 and abandoned.failure.startswith("abandoned")
    assert abandoned.catch_time is None and not abandoned.caught
