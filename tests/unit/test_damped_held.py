"""`damped` told which trials caught and held the bar (`continuous.success:
catch_and_tolerance`): after its first held catch it keeps to the catch. The fit has an offset
between held and missed trials, a step whose trial misses halves the next one, a stall probes
every coefficient around the best trial and fits from there on (or stops the learner), and a
later move's retry starts from the attempt's best held catch. Without a held catch (and so
under `catch`, where the first held catch ends the move) only the stall's probes act."""

from __future__ import annotations

import numpy as np
import pytest

from brachi.learning import Point, Problem, make_learner
from brachi.learning.affine import RESTART_AFTER
from brachi.learning.loop import drive
from brachi.learning.moves import HELD, best_held
from brachi.learning.session import LearnResult

N = 6
RNG = np.random.default_rng(23)
W_TRUE = RNG.normal(size=(N, N)) + 3 * np.eye(N)
OFFSET = RNG.normal(scale=0.5, size=N)
JUMP = np.array([0.0, 0.0, 0.0, 0.0, 5.0, -3.0])  # a missed trial's indices, read elsewhere
R_STAR = RNG.uniform(0.9, 1.1, size=N)


def caught(r: np.ndarray) -> bool:
    return bool(r[0] > 1.02)


def branched(r: np.ndarray) -> np.ndarray:
    """Indices on two branches: one slope, apart by JUMP where the bar was missed."""
    return W_TRUE @ r + OFFSET + (0.0 if caught(r) else 1.0) * JUMP


def problem(target: np.ndarray | None = None) -> Problem:
    return Problem(start=np.ones(N), target=branched(R_STAR) if target is None else target,
                   tolerance=np.full(N, 1e-3), alpha=0.05, bounds=(0.25, 2.5),
                   max_change=0.5)


def told_simplex(learner, perf=branched) -> list[Point]:
    simplex = learner.propose()
    xs = [p.x for p in simplex]
    learner.tell(xs, [perf(x) for x in xs], held=[caught(x) for x in xs])
    return simplex


def test_the_fit_has_an_offset_between_held_and_missed_trials() -> None:
    learner = make_learner("damped", problem())
    simplex = told_simplex(learner)
    assert [caught(p.x) for p in simplex] == [False, True, False, False, False, False, False]
    x = np.ones(N) + np.array([0.03, 0.02, -0.01, 0.0, 0.01, 0.0])  # held: W, c and the jump
    learner.tell([x], [branched(x)], held=[caught(x)])  # are then all determined
    W, _ = learner.model()
    np.testing.assert_allclose(W, W_TRUE, atol=1e-9)  # the slope, not the jump
    blind = make_learner("damped", problem())
    xs = [p.x for p in blind.propose()]
    blind.tell(xs, [branched(x) for x in xs])  # not told which held: the jump is in W
    assert not np.allclose(blind.model()[0], W_TRUE, atol=1e-3)


def test_a_step_whose_trial_misses_halves_the_next_one_after_a_held_catch() -> None:
    learner = make_learner("damped", problem(target=W_TRUE @ R_STAR + OFFSET))
    told_simplex(learner, perf=lambda r: W_TRUE @ r + OFFSET)
    lengths = []
    (step,) = learner.propose()
    for k, held in enumerate((False, False, True)):
        x = step.x + 0.01 * k  # (where the steps land does not matter here)
        learner.tell([x], [W_TRUE @ x + OFFSET], held=[held])
        lengths.append(learner.shrink)
    assert lengths == [0.5, 0.25, 1.0]


def test_without_a_held_catch_a_missed_step_is_not_shortened() -> None:
    far = 1.3 * R_STAR  # p* on the missed branch, well away from the simplex
    learner = make_learner("damped", problem(target=W_TRUE @ far + OFFSET + JUMP))
    simplex = learner.propose()
    xs = [p.x for p in simplex]
    learner.tell(xs, [branched(x) for x in xs], held=[False] * len(xs))
    (step,) = learner.propose()
    learner.tell([step.x], [branched(step.x)], held=[False])
    assert learner.shrink == 1.0 and learner.local is None


@pytest.mark.parametrize("held", [True, False])
def test_steps_that_do_not_lower_the_error_probe_around_the_best(held) -> None:
    """After a held catch, and before any (a fit over far trials can stall there too)."""
    learner = make_learner("damped", problem(target=W_TRUE @ R_STAR + OFFSET))
    xs = [p.x for p in learner.propose()]
    learner.tell(xs, [W_TRUE @ x + OFFSET for x in xs], held=[held] * len(xs))
    best = learner.xs[learner.best].copy()
    for _ in range(RESTART_AFTER):  # worse steps, their trials read far off
        (step,) = learner.propose()
        assert step.role == "current"
        learner.tell([step.x], [W_TRUE @ step.x + OFFSET + 50.0], held=[held])
    probes = learner.propose()
    assert [p.role for p in probes] == ["probe"] * N
    assert [p.coefficient for p in probes] == list(range(N))
    np.testing.assert_allclose(np.array([p.x for p in probes]) - best, 0.05 * np.eye(N))
    assert "probed every coefficient around the best trial" in learner.notes[-1]
    xs = [p.x for p in probes]
    learner.tell(xs, [W_TRUE @ x + OFFSET for x in xs], held=[held] * N)
    W, _ = learner.model()  # the best trial and the probes: the worse steps are left out
    np.testing.assert_allclose(W, W_TRUE, atol=1e-9)


def test_a_step_onto_a_trial_already_run_restarts_then_stops_the_learner() -> None:
    hit = np.ones(N) + 0.05 * np.eye(N)[0]  # the simplex's first probe holds and meets p*:
    learner = make_learner("damped", problem(target=W_TRUE @ hit + OFFSET))  # a nil step
    simplex = learner.propose()
    xs = [p.x for p in simplex]
    learner.tell(xs, [W_TRUE @ x + OFFSET for x in xs], held=[True] * len(xs))
    probes = learner.propose()
    assert [p.role for p in probes] == ["probe"] * N
    assert "from a trial already run" in learner.notes[-1]
    xs = [p.x for p in probes]
    learner.tell(xs, [W_TRUE @ x + OFFSET for x in xs], held=[True] * len(xs))
    assert learner.propose() == []
    assert learner.stopped is not None and "after a restart" in learner.stopped


def test_the_simplex_counts_as_the_restart_around_the_start() -> None:
    start = np.ones(N)  # the start holds and meets p*: the step from it is nil, and its
    learner = make_learner("damped", problem(target=W_TRUE @ start + OFFSET))  # simplex
    simplex = learner.propose()  # probed every coefficient around it already
    xs = [p.x for p in simplex]
    learner.tell(xs, [W_TRUE @ x + OFFSET for x in xs], held=[True] * len(xs))
    assert learner.propose() == [] and "after a restart" in learner.stopped


class Recorder:
    """A learner that tells what `drive` told it."""

    name, told_held, stopped = "recorder", True, None

    def __init__(self) -> None:
        self.notes: list[str] = []
        self.calls: list[object] = []
        self.estimate = np.zeros(1)

    def propose(self) -> list[Point]:
        return [Point(np.zeros(1)), Point(np.ones(1), "probe")]

    def tell(self, points, performances, held=None) -> None:
        self.calls.append(held)


@pytest.mark.parametrize(("said", "told"), [
    ((True,), [True, True]), ((False,), [False, False]), ((None,), None), ((), None)])
def test_drive_tells_which_trials_held_only_when_evaluate_says(said, told) -> None:
    learner = Recorder()
    drive(learner, lambda i, s, p: (np.zeros(1), False, *said), budget=2)
    assert learner.calls == [told]


def trial(index: int, cost: float, held: bool, r1: float) -> dict:
    return {"index": index, "cost": cost, "held": held, "coefficients": {"r1": r1}}


def test_a_retry_starts_from_the_attempts_best_held_catch() -> None:
    result = LearnResult(False, 3, 4, {}, trials=[
        trial(0, 9.0, False, 1.0), trial(1, 2.0, True, 1.1), trial(2, 1.5, True, 1.2),
        trial(3, 0.5, False, 1.3)])
    assert best_held(result, "the move before") == {"r1": 1.2}
    assert best_held(result, f"attempt 1's {HELD}") is None  # then another start
    assert best_held(result, f"attempt 1's {HELD}", others=False) == {"r1": 1.2}  # none left
    result.trials = [trial(0, 1.0, True, 1.0), trial(1, 2.0, True, 1.1)]
    assert best_held(result, "the move before") is None  # it started there
    result.trials = [trial(0, 1.0, False, 1.0)]
    assert best_held(result, "the move before") is None


@pytest.mark.parametrize("name", ["damped", "affine"])
def test_the_first_simplex_stays_within_the_bounds(name: str) -> None:
    # a later move may start from a learned point at a bound (a timing at its window's edge):
    # its probe of that coefficient goes the other way, so the value it records is the one
    # that acts
    start = np.ones(N)
    start[2] = 2.5
    learner = make_learner(name, Problem(start=start, target=branched(R_STAR),
                                         tolerance=np.full(N, 1e-3), alpha=0.05,
                                         bounds=(0.25, 2.5), max_change=0.5))
    probes = [p.x for p in learner.propose() if p.role == "probe"]
    assert len(probes) == N and all(np.all(x <= 2.5) for x in probes)
    assert probes[2][2] == pytest.approx(2.45)
