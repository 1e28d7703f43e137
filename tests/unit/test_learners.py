"""Every learner on plain numpy maps, through the same ask/tell loop: no simulator.

Trial counts are the ones theory gives: the paper's rule spends n trials a step and is exact
in one step on a linear map through the origin; Broyden spends n, then about one a step; the
affine fit is exact after its n + 1 simplex trials on an affine map.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brachi.learning import LEARNERS, Learner, LearnerUnavailable, Point, Problem, make_learner
from brachi.learning.loop import drive

N = 6
RNG = np.random.default_rng(11)
W_TRUE = RNG.normal(size=(N, N)) + 3 * np.eye(N)
R_STAR = RNG.uniform(0.8, 1.3, size=N)
OFFSET = RNG.normal(scale=0.5, size=N)


def linear(r: np.ndarray) -> np.ndarray:
    return W_TRUE @ r


def affine(r: np.ndarray) -> np.ndarray:
    return W_TRUE @ r + OFFSET


def mildly_nonlinear(r: np.ndarray) -> np.ndarray:
    return W_TRUE @ r + OFFSET + 0.2 * np.sin(2 * r) + 0.1 * r**2


def problem_for(perf, tolerance: float = 1e-3, seed: int = 0) -> Problem:
    return Problem(start=np.ones(N), target=perf(R_STAR), tolerance=np.full(N, tolerance),
                   alpha=0.05, bounds=(0.25, 2.5), max_change=0.5, seed=seed)


def solve(name: str, perf, budget: int = 200, accuracy: float = 1e-7, tolerance: float = 1e-3,
          seed: int = 0):
    """Drive learner `name` until a *current* point lies within `accuracy` of the root."""
    problem = problem_for(perf, tolerance, seed)
    learner = make_learner(name, problem)
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        return perf(point.x), bool(np.max(np.abs(point.x - R_STAR)) < accuracy)

    return drive(learner, evaluate, budget), asked, learner


@pytest.mark.parametrize("name", list(LEARNERS))
def test_every_learner_has_the_interface(name: str) -> None:
    learner = make_learner(name, problem_for(linear))
    assert isinstance(learner, Learner)
    assert learner.name == name
    first = learner.propose()
    assert first and all(isinstance(p, Point) and p.x.shape == (N,) for p in first)
    np.testing.assert_array_equal(learner.estimate.shape, (N,))


def test_unknown_learner_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown learner 'gauss'"):
        make_learner("gauss", problem_for(linear))


# --------------------------------------------------------------------------- newton


def test_newton_is_exact_in_one_step_on_a_linear_map_through_the_origin() -> None:
    outcome, asked, _ = solve("newton", linear)
    assert outcome.success and outcome.n_trials == N + 1  # r, n - 1 probes, then the root
    assert [p.role for p in asked] == ["current"] + ["probe"] * (N - 1) + ["current"]
    assert [p.coefficient for p in asked[1:N]] == list(range(N - 1))
    np.testing.assert_allclose(outcome.estimate, R_STAR, atol=1e-9)


def test_newton_converges_only_linearly_on_an_affine_map() -> None:
    # W = P R^-1 assumes p = W r: an offset makes each step a secant through the origin
    outcome, _, _ = solve("newton", affine, budget=400)
    assert outcome.success
    assert outcome.n_trials > 2 * N + 1


# --------------------------------------------------------------------------- broyden


def test_broyden_on_a_linear_map_needs_n_trials_then_one() -> None:
    outcome, asked, _ = solve("broyden", linear)
    assert outcome.success and outcome.n_trials == N + 1
    np.testing.assert_allclose(outcome.estimate, R_STAR, atol=1e-9)


def test_broyden_reuses_trials_on_an_affine_map() -> None:
    newton, _, _ = solve("newton", affine, budget=400)
    outcome, asked, _ = solve("broyden", affine)
    assert outcome.success
    probes = sum(p.role == "probe" for p in asked)
    # one probe batch; then about one trial a step (Broyden ends within 2n steps on a linear
    # system, Gay 1979)
    assert probes == N - 1
    assert outcome.n_trials <= N + 2 * N
    assert outcome.n_trials < newton.n_trials / 3


def test_broyden_reprobes_the_best_point_when_its_steps_stop_helping() -> None:
    learner = make_learner("broyden", problem_for(linear))
    first = learner.propose()
    learner.tell([p.x for p in first], [linear(p.x) for p in first])
    costs = [learner.problem.cost(linear(p.x)) for p in first]
    best = first[int(np.argmin(costs))].x  # probes count: they are measured points too
    np.testing.assert_array_equal(learner.estimate, best)
    for _ in range(2):  # two steps whose error is worse than the best point's
        (step,) = learner.propose()
        learner.tell([step.x], [linear(step.x) + 100.0])
    again = learner.propose()
    assert [p.role for p in again] == ["current"] + ["probe"] * (N - 1)  # the paper's batch
    np.testing.assert_array_equal(again[0].x, best)
    np.testing.assert_allclose(again[1].x - best, 0.05 * np.eye(N)[0])
    # a second measurement of the best point is averaged with the first
    shifted = [linear(p.x) + (1e-4 if i == 0 else 0.0) for i, p in enumerate(again)]
    learner.tell([p.x for p in again], shifted)
    _, measured = learner.seen[best.tobytes()]
    assert len(measured) == 2
    np.testing.assert_allclose(np.mean(measured, axis=0), linear(best) + 5e-5)


def test_broyden_converges_on_a_mildly_nonlinear_map() -> None:
    outcome, _, _ = solve("broyden", mildly_nonlinear, accuracy=1e-6)
    assert outcome.success and outcome.n_trials <= 3 * N


# --------------------------------------------------------------------------- affine, damped


def test_affine_fits_an_affine_map_from_its_simplex_then_steps_to_the_root() -> None:
    outcome, asked, learner = solve("affine", affine)
    assert outcome.success and outcome.n_trials == N + 2  # n + 1 simplex trials, then the root
    assert [p.coefficient for p in asked[1:N + 1]] == list(range(N))
    W, c = learner.model()
    np.testing.assert_allclose(W, W_TRUE, atol=1e-8)
    np.testing.assert_allclose(c, OFFSET, atol=1e-8)


@pytest.mark.parametrize("name", ["affine", "damped"])
def test_affine_models_converge_on_a_mildly_nonlinear_map(name: str) -> None:
    outcome, _, _ = solve(name, mildly_nonlinear, accuracy=1e-6)
    assert outcome.success, outcome.message
    assert outcome.n_trials <= N + 1 + 3 * N


def test_damped_steps_are_shorter_than_undamped_ones_and_damping_adapts() -> None:
    problem = problem_for(affine)
    plain, damped = make_learner("affine", problem), make_learner("damped", problem)
    for learner in (plain, damped):
        simplex = learner.propose()
        learner.tell([p.x for p in simplex], [affine(p.x) for p in simplex])
    (a,), (b,) = plain.propose(), damped.propose()
    assert 0 < np.linalg.norm(b.x - 1) < np.linalg.norm(a.x - 1)
    lam = damped.lam
    damped.tell([b.x], [affine(b.x)])  # closer to the root: damping shrinks
    assert damped.lam == pytest.approx(lam / 3)
    (c,) = damped.propose()
    damped.tell([c.x], [affine(c.x) + 50.0])  # a worse trial: damping grows
    assert damped.lam == pytest.approx(lam / 3 * 4)


def test_damped_approaches_the_root_of_a_linear_map_geometrically() -> None:
    outcome, asked, _ = solve("damped", linear, accuracy=1e-6)
    assert outcome.success and outcome.n_trials <= N + 1 + 12
    distances = [np.max(np.abs(p.x - R_STAR)) for p in asked[N + 1:]]
    assert all(b < a for a, b in zip(distances, distances[1:], strict=False))


# --------------------------------------------------------------------------- baselines


def test_cma_finds_a_point_within_tolerance_and_is_seeded() -> None:
    def within(perf, seed: int):
        problem = problem_for(perf, tolerance=0.05, seed=seed)
        learner = make_learner("cma", problem)
        xs: list[np.ndarray] = []

        def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
            xs.append(point.x)
            p = perf(point.x)
            return p, bool(np.all(np.abs(p - problem.target) < problem.tolerance))

        return drive(learner, evaluate, 600), xs

    state = np.random.get_state()[1].copy()
    first, xs = within(affine, seed=3)
    assert first.success, first.message
    assert np.array_equal(np.random.get_state()[1], state)  # no global random state used
    again, ys = within(affine, seed=3)
    other, zs = within(affine, seed=4)
    assert again.n_trials == first.n_trials and np.array_equal(xs[0], ys[0])
    assert not np.array_equal(xs[0], zs[0])
    assert all(np.all((x >= 0.25) & (x <= 2.5)) for x in xs)


def test_cma_proposes_its_default_population_around_the_start() -> None:
    learner = make_learner("cma", problem_for(linear))
    points = learner.propose()
    assert len(points) == 4 + int(3 * np.log(N))  # cma's default popsize
    spread = np.std([p.x for p in points], axis=0)
    assert np.all((spread > 0.02) & (spread < 0.3))  # sigma0 = 0.1


def test_fdls_differences_with_step_alpha_then_converges_on_an_affine_map() -> None:
    outcome, asked, _ = solve("fdls", affine, accuracy=1e-5)
    assert outcome.success, outcome.message
    assert asked[0].role == "current"
    probes = asked[1:N + 1]
    assert [p.role for p in probes] == ["probe"] * N
    np.testing.assert_allclose([p.x - 1 for p in probes], 0.05 * np.eye(N))
    assert outcome.n_trials <= 8 * (N + 1)


def test_fdls_replays_scipy_exactly() -> None:
    # the replay must retrace least_squares: every point it asks for is new
    _, asked, _ = solve("fdls", mildly_nonlinear, budget=60, accuracy=0.0)
    keys = [p.x.tobytes() for p in asked]
    assert len(keys) == len(set(keys))


# --------------------------------------------------------------------------- the loop


def test_the_loop_keeps_the_budget_and_notes_a_probe_that_succeeds() -> None:
    learner = make_learner("newton", problem_for(linear))

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        return linear(point.x), index == 2  # a probe "succeeds": the run goes on

    outcome = drive(learner, evaluate, budget=9)
    assert not outcome.success and outcome.n_trials == 9 and outcome.first_success == 2
    assert outcome.steps == 2 and "within 9 trials" in outcome.message
    assert len(outcome.wall) == 9


def test_newton_runs_a_failed_probe_again_and_goes_on() -> None:
    """Recovery from failed trials is tested in full in tests/engine/test_recovery.py."""
    learner = make_learner("newton", problem_for(linear))
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        return np.full(N, np.nan) if index == 3 else linear(point.x), False

    outcome = drive(learner, evaluate, budget=50)
    assert not outcome.success and outcome.n_trials == 50
    assert asked[6].coefficient == asked[3].coefficient == 2  # run again, half the offset
    assert asked[6].x[2] - asked[0].x[2] == pytest.approx(0.025)
    assert any("running it again" in note for note in learner.notes)


def test_the_scenario_model_names_exactly_the_learners_that_exist() -> None:
    from typing import get_args

    from brachi.config.models import LearningSpec

    assert set(get_args(LearningSpec.model_fields["learner"].annotation)) == set(LEARNERS)
    problem = Problem(start=np.ones(2), target=np.zeros(2), tolerance=np.ones(2))
    for name in LEARNERS:
        assert make_learner(name, problem).name == name


# --------------------------------------------------------------------------- jacobian


def quadratic_bend(r: np.ndarray) -> np.ndarray:
    """Mildly nonlinear: p = W r + 0.1 (r - 1)^2, elementwise."""
    return W_TRUE @ r + 0.1 * (r - 1) ** 2


def reach(name: str, perf, budget: int, tolerance: float = 1e-3, n: int = N,
          r_star: np.ndarray = R_STAR, seed: int = 0):
    """Drive learner `name` until a current point's performance is within `tolerance` of
    p* = perf(r_star) on every index (the scenario's catch_and_tolerance, on a map)."""
    problem = Problem(start=np.ones(n), target=perf(r_star), tolerance=np.full(n, tolerance),
                      seed=seed)
    learner = make_learner(name, problem)
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        p = perf(point.x)
        return p, bool(np.all(np.abs(p - problem.target) < problem.tolerance))

    return drive(learner, evaluate, budget), asked, learner


def test_jacobian_on_a_linear_map_is_exact_after_the_papers_first_batch() -> None:
    outcome, asked, learner = solve("jacobian", linear)
    assert outcome.success and outcome.n_trials == N + 1 <= N + 3
    assert [p.role for p in asked] == ["current"] + ["probe"] * (N - 1) + ["current"]
    assert learner.fallbacks == 0 and learner.notes == []
    np.testing.assert_allclose(outcome.estimate, R_STAR, atol=1e-9)


def test_jacobian_reaches_tolerance_on_a_mildly_nonlinear_map_one_trial_a_step() -> None:
    outcome, asked, learner = reach("jacobian", quadratic_bend, budget=N + 4)
    assert outcome.success, outcome.message
    assert sum(p.role == "probe" for p in asked) == N - 1  # W measured once, then kept
    assert learner.fallbacks == 0


def test_jacobian_falls_back_to_a_fresh_w_when_the_first_one_is_wrong() -> None:
    runs = [0]

    def slope_doubles(r: np.ndarray) -> np.ndarray:  # after the first batch: the first W is wrong
        runs[0] += 1
        return W_TRUE @ r * (1 if runs[0] <= N else 2)

    outcome, asked, learner = reach("jacobian", slope_doubles, budget=3 * N)
    assert outcome.success, outcome.message
    assert any("fallback 1: a fresh W around the best point" in note for note in learner.notes)
    batches = [i for i, p in enumerate(asked) if p.role == "probe" and p.coefficient == 0]
    assert len(batches) >= 2  # the paper's batch again ...
    np.testing.assert_array_equal(asked[batches[1] - 1].x, np.ones(N))  # ... at the best point


def test_jacobian_steps_never_move_a_coefficient_more_than_max_change() -> None:
    far = np.full(N, 1.9)  # W^-1 e moves every coefficient by about 0.9
    outcome, asked, learner = reach("jacobian", linear, budget=40, r_star=far)
    assert outcome.success, outcome.message
    steps = [p.x for p in asked if p.role == "current"]
    assert all(np.max(np.abs(b - a)) <= 0.5 + 1e-9 for a, b in zip(steps, steps[1:],
                                                                    strict=False))
    assert any("took the damped step" in note for note in learner.notes)


def test_jacobian_holds_a_coefficient_at_the_bound_its_step_would_cross() -> None:
    # the root wants coefficient 1 beyond its upper bound: the learner ends at the bound with
    # the others re-solved, says so, and never steps outside the bounds
    beyond = R_STAR.copy()
    beyond[0] = 2.9
    problem = Problem(start=np.ones(N), target=linear(beyond), tolerance=np.full(N, 1e-3),
                      alpha=0.05, bounds=(0.25, 2.5), max_change=0.5)
    learner = make_learner("jacobian", problem)
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        return linear(point.x), False

    drive(learner, evaluate, 30)
    assert all(np.all((p.x >= 0.25) & (p.x <= 2.5)) for p in asked if p.role == "current")
    assert any("the step would take coefficient 1 past its bound; held at the bound"
               in note for note in learner.notes)
    assert learner.estimate[0] == pytest.approx(2.5)
    # the others: the least-squares answer with coefficient 1 at its bound
    S = 1 / problem.tolerance
    rest = np.linalg.lstsq(S[:, None] * W_TRUE[:, 1:], S * (problem.target - 2.5 * W_TRUE[:, 0]),
                           rcond=None)[0]
    np.testing.assert_allclose(learner.estimate[1:], rest, atol=1e-6)


def test_jacobian_takes_a_failed_step_again_with_half_the_radius() -> None:
    learner = make_learner("jacobian", problem_for(linear))
    batch = learner.propose()
    learner.tell([p.x for p in batch], [linear(p.x) for p in batch])
    (step,) = learner.propose()
    learner.tell([step.x], [np.full(N, np.nan)])
    assert learner.radius == 0.25 and "the trial failed" in learner.notes[-1]
    (again,) = learner.propose()
    assert np.max(np.abs(again.x - 1)) <= 0.25 + 1e-9


# --------------------------------------------------------------------------- bo

W_SMALL = np.array([[3.0, 1.0, 0.0], [0.5, 2.0, 0.3], [0.0, 0.4, 2.5]])
R_SMALL = np.array([1.2, 0.85, 1.1])


def small_linear(r: np.ndarray) -> np.ndarray:
    return W_SMALL[:r.size, :r.size] @ r


def small_bend(r: np.ndarray) -> np.ndarray:
    return small_linear(r) + 0.1 * (r - 1) ** 2


@pytest.mark.parametrize("perf", [small_linear, small_bend], ids=["linear", "bend"])
def test_bo_reaches_tolerance_on_two_coefficients_within_30_trials(perf) -> None:
    outcome, asked, _ = reach("bo", perf, budget=30, tolerance=0.1, n=2, r_star=R_SMALL[:2])
    assert outcome.success, outcome.message
    assert all(p.role == "current" for p in asked)


def test_bo_improves_on_the_start_of_a_three_coefficient_quadratic_cost() -> None:
    # a cost whose square is quadratic in r, its minimum 30 tolerances from the start; 12
    # trials (the start, 3 random points, 8 suggestions) keep the test quick
    outcome, asked, learner = reach("bo", small_linear, budget=12, tolerance=0.01, n=3,
                                    r_star=R_SMALL)
    start_cost = learner.problem.cost(small_linear(np.ones(3)))
    assert learner.best_cost < start_cost / 2
    np.testing.assert_array_equal(asked[0].x, np.ones(3))  # the first trial is the start


def test_bo_is_seeded_stays_in_its_box_and_leaves_global_random_state_alone() -> None:
    def first_points(seed: int) -> list[np.ndarray]:
        problem = Problem(start=np.full(3, 2.3), target=np.zeros(3), tolerance=np.ones(3),
                          seed=seed)
        learner = make_learner("bo", problem)
        xs = []
        for _ in range(6):
            (point,) = learner.propose()
            assert point.role == "current"
            xs.append(point.x)
            learner.tell([point.x], [small_linear(point.x)])
        return xs

    state = np.random.get_state()[1].copy()
    xs = first_points(3)
    assert np.array_equal(np.random.get_state()[1], state)
    assert all(np.array_equal(a, b) for a, b in zip(xs, first_points(3), strict=True))
    assert not np.array_equal(xs[1], first_points(4)[1])
    # the box: bounds (0.25, 2.5) intersected with start +- max_change (2.3 +- 0.5)
    assert all(np.all((x >= 1.8) & (x <= 2.5)) for x in xs)


def test_bo_registers_a_failed_trial_as_a_large_cost() -> None:
    learner = make_learner("bo", problem_for(linear, tolerance=1.0))
    costs = []
    for k in range(3):
        (point,) = learner.propose()
        p = np.full(N, np.nan) if k == 2 else linear(point.x)
        costs.append(learner.problem.cost(p))
        learner.tell([point.x], [p])
    assert "the trial failed" in learner.notes[-1]
    assert learner.optimizer.space.target[-1] == pytest.approx(-2 * max(costs[:2]))


def test_bo_without_its_package_names_the_extra(monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "bayes_opt", None)
    with pytest.raises(LearnerUnavailable, match=r"pip install 'brachi\[bo\]'"):
        make_learner("bo", problem_for(linear))


def test_a_missing_optional_learner_stops_the_command_before_any_file(
        invoke, tmp_path, monkeypatch) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "bayes_opt" else real(name, *a))
    out = tmp_path / "run"
    scenario = Path(__file__).resolve().parents[2] / "scenarios" / "overhand.yaml"
    result = invoke("learn", scenario, "--learner", "bo", "--out", str(out))
    assert result.exit_code == 2
    assert "the learner 'bo' needs the bayes_opt package: pip install 'brachi[bo]'" in \
        result.stderr
    assert "Traceback" not in result.output and not out.exists()


def test_the_runnable_learners_leave_out_one_whose_package_is_missing(monkeypatch) -> None:
    import importlib.util

    from brachi.learning import runnable_learners

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "bayes_opt" else real(name, *a))
    names, skipped = runnable_learners()
    assert names == [n for n in LEARNERS if n != "bo"]
    assert skipped == ["the learner 'bo' needs the bayes_opt package: pip install 'brachi[bo]'"]


def test_jacobian_given_a_w_measures_the_start_alone_then_steps() -> None:
    # another move's W: the start point is measured by itself, then one trial a step
    problem = problem_for(linear)
    given = Problem(**{**problem.__dict__, "jacobian": W_TRUE})
    learner = make_learner("jacobian", given)
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        return linear(point.x), bool(np.max(np.abs(point.x - R_STAR)) < 1e-7)

    outcome = drive(learner, evaluate, 20)
    assert outcome.success and outcome.n_trials == 2
    assert [p.role for p in asked] == ["current", "current"]
    np.testing.assert_array_equal(asked[0].x, np.ones(N))


def test_the_loop_ends_at_a_probe_that_succeeds_when_any_role_counts() -> None:
    problem = problem_for(linear)

    def probe_one_catches(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        return linear(point.x), index == 1  # the first probe

    plain = drive(make_learner("newton", problem), probe_one_catches, 20)
    assert plain.first_success == 1 and plain.n_trials > 2
    anyrole = drive(make_learner("newton", problem), probe_one_catches, 20, any_role=True)
    assert anyrole.success and anyrole.n_trials == 2 and anyrole.success_index == 1
    assert not np.array_equal(anyrole.estimate, np.ones(N))  # the probe's point


@pytest.mark.parametrize("name", ["newton", "broyden", "affine", "damped", "jacobian"])
def test_a_learner_with_fewer_indices_than_coefficients_reaches_them(name: str) -> None:
    # 3 indices, 6 coefficients: W is 3 x 6; a step solves W dr = e in least squares
    W3 = W_TRUE[:3]
    problem = Problem(start=np.ones(N), target=W3 @ R_STAR, tolerance=np.full(3, 1e-3),
                      alpha=0.05, bounds=(0.25, 2.5), max_change=0.5)
    learner = make_learner(name, problem)

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        p = W3 @ point.x
        return p, bool(np.all(np.abs(p - problem.target) < problem.tolerance))

    outcome = drive(learner, evaluate, 40)
    assert outcome.success, outcome.message


def test_a_learner_probes_with_its_own_alpha_when_the_scenario_gives_one() -> None:
    from brachi.config import load_scenario
    from brachi.learning.session import problem_of

    root = Path(__file__).resolve().parents[2]
    scenario, _ = load_scenario(root / "scenarios" / "overhand.yaml",
                                ["learning.alphas.jacobian=0.2"])
    start = np.ones(len(scenario.learning.coefficients))
    assert problem_of(scenario, start, learner="jacobian").alpha == 0.2
    assert problem_of(scenario, start, learner="newton").alpha == scenario.learning.alpha
    assert problem_of(scenario, start).alpha == scenario.learning.alpha  # the scenario's own
    first = make_learner("jacobian", problem_of(scenario, start, learner="jacobian")).propose()
    assert [p.x[p.coefficient] - 1.0 for p in first if p.role == "probe"] == pytest.approx(
        [0.2] * 5)


def test_a_learned_timing_coefficient_is_bounded_where_it_still_moves_its_onset() -> None:
    from brachi.config import load_scenario
    from brachi.control import timing_range
    from brachi.learning.base import step_within
    from brachi.learning.session import problem_of

    root = Path(__file__).resolve().parents[2]
    scenario, tree = load_scenario(root / "scenarios" / "overhand.yaml")
    names = scenario.learning.coefficients
    problem = problem_of(scenario, np.ones(len(names)), names, tree=tree)
    low, high = problem.bounds
    j = names.index("t3")
    assert high[j] == pytest.approx(timing_range(tree, "t3")[1])
    assert high[j] < scenario.learning.bounds[1]
    assert low[j] == scenario.learning.bounds[0]  # the scenario's bound is the tighter there
    assert high[names.index("r3")] == scenario.learning.bounds[1]
    r = np.ones(len(names))
    r[j] = 1.8
    x, acted = step_within(r, 0.4 * np.eye(len(names))[j], problem)  # to 2.2: past the range
    assert x[j] == pytest.approx(high[j]) and any("t3" in line and "bound" in line
                                                   for line in acted)
