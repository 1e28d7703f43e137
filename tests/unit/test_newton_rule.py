"""The paper's rule on plain math: no simulator."""

import numpy as np
import pytest

from brachi.learning.base import Problem, step_within
from brachi.learning.loop import drive
from brachi.learning.newton import (
    NewtonLearner,
    SingularStep,
    bounded_step,
    bounded_step_in_box,
    newton_step,
    probe_points,
)


def test_probe_points_perturb_one_coefficient_each() -> None:
    r = np.array([1.0, 2.0, 3.0])
    R = probe_points(r, 0.05)
    assert R.shape == (3, 3)
    np.testing.assert_array_equal(R[:, 0], r)
    np.testing.assert_allclose(R[:, 1], [1.05, 2.0, 3.0])
    np.testing.assert_allclose(R[:, 2], [1.0, 2.05, 3.0])


def test_one_step_lands_on_the_root_of_a_linear_map() -> None:
    rng = np.random.default_rng(7)
    W_true = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    r_star = rng.uniform(0.5, 1.5, size=6)
    p_star = W_true @ r_star
    r = np.ones(6)
    R = probe_points(r, 0.05)
    P = W_true @ R
    step = newton_step(R, P, p_star)
    np.testing.assert_allclose(step.W, W_true, atol=1e-9)
    np.testing.assert_allclose(r + step.dr, r_star, atol=1e-9)


def test_mildly_nonlinear_map_converges() -> None:
    # W = P R^-1 is a secant through the origin, not the Jacobian: convergence is linear, each
    # step cutting the error by about the map's curvature over its slope (here ~8x).
    def perf(r: np.ndarray) -> np.ndarray:
        return np.array([2 * r[0] + 0.1 * r[1] ** 2, r[1] + 0.2 * np.sin(r[0])])

    r_star = np.array([1.2, 0.8])
    target = perf(r_star)
    r = np.ones(2)
    errors = []
    for _ in range(6):
        R = probe_points(r, 0.05)
        P = np.column_stack([perf(R[:, j]) for j in range(R.shape[1])])
        r = r + newton_step(R, P, target).dr
        errors.append(np.linalg.norm(r - r_star))
    assert errors[0] < 0.02
    assert errors[-1] < 1e-6
    assert all(b < a / 5 for a, b in zip(errors, errors[1:], strict=False))


def test_singular_w_is_reported() -> None:
    R = probe_points(np.ones(2), 0.05)
    P = np.array([[1.0, 1.0], [2.0, 2.0]]) @ R  # rank one
    with pytest.raises(SingularStep, match="W is ill-conditioned"):
        newton_step(R, P, np.array([1.0, 1.0]))


def test_clamp_keeps_direction_and_says_so() -> None:
    problem = Problem(start=np.zeros(2), target=np.zeros(2), tolerance=np.ones(2),
                      max_change=0.5, names=("r3", "r4"))
    x, acted = step_within(np.ones(2), np.array([1.0, -0.25]), problem)
    np.testing.assert_allclose(x, [1.5, 0.875])
    assert acted == ["the step was scaled to 0.5 of its length so no coefficient moves more "
                     "than max_change 0.5"]
    x, acted = step_within(np.ones(2), np.array([0.1, -0.2]), problem)
    np.testing.assert_allclose(x, [1.1, 0.8])
    assert acted == []
    x, acted = step_within(np.array([2.4, 1.0]), np.array([0.3, 0.0]), problem)
    assert x[0] == problem.bounds[1] and acted == ["r3 2.7 kept at the bound 2.5"]


def _linear_run(max_change: float) -> tuple[NewtonLearner, object]:
    W = np.array([[2.0, 0.3, 0.0], [0.1, 1.5, 0.2], [0.0, 0.4, 1.0]])
    r_star = np.array([1.3, 0.8, 1.1])
    problem = Problem(start=np.ones(3), target=W @ r_star, tolerance=np.full(3, 1e-6),
                      max_change=max_change, names=("r3", "r4", "r5"))
    learner = NewtonLearner(problem)

    def evaluate(index, step, point):
        p = W @ point.x
        return p, bool(np.all(np.abs(p - problem.target) <= problem.tolerance))

    return learner, drive(learner, evaluate, budget=40)


def test_the_pure_rule_needs_no_rail_on_a_linear_map() -> None:
    learner, outcome = _linear_run(max_change=0.5)
    assert outcome.success and outcome.steps == 2  # one step lands on the root
    assert learner.notes == []


def test_a_rail_that_acts_is_a_note() -> None:
    learner, outcome = _linear_run(max_change=0.1)  # the first step needs 0.3: clamped
    assert outcome.success and outcome.steps > 2
    assert learner.notes[0].startswith("step 1: W^-1 e would move r3 by +0.3; took the damped "
                                       "step that moves no coefficient more than 0.1")
    assert all("more than 0.1" in note for note in learner.notes)


def test_the_bounded_step_keeps_its_size_and_fixes_more_than_a_scaled_newton_step() -> None:
    # one strong and one weak direction: W^-1 e is huge along the weak one
    W = np.array([[1.0, 1.0], [1.0, 1.001]])
    e, tol = np.array([0.3, 0.2]), np.array([0.1, 0.1])
    newton = np.linalg.solve(W, e)
    scaled = newton * 0.5 / np.max(np.abs(newton))
    dr, lam = bounded_step(W, e, tol, radius=0.5)
    assert lam is not None and np.max(np.abs(dr)) == pytest.approx(0.5, rel=1e-6)
    left = lambda d: float(np.linalg.norm((e - W @ d) / tol))  # noqa: E731
    assert left(dr) < 0.5 * left(scaled)  # scaling keeps the weak direction, and fixes little
    small, none = bounded_step(W, e, tol, radius=1e3)
    assert none is None  # it fits: the Newton step
    np.testing.assert_allclose(small, newton)


def test_the_step_in_the_box_holds_a_coefficient_at_its_bound_and_solves_for_the_others() -> None:
    # r1 sits at its upper bound and the step wants it higher: clipping after the solve
    # keeps r2's change, chosen as if r1 moved; the step in the box solves for r2 alone
    W = np.array([[1.0, 0.5], [0.2, 1.0]])
    tol = np.array([0.1, 0.1])
    problem = Problem(start=np.ones(2), target=np.zeros(2), tolerance=tol,
                      bounds=(0.25, 2.5), max_change=0.5)
    r = np.array([2.5, 1.0])
    e = np.array([0.3, 0.0])
    free, _ = bounded_step(W, e, tol, radius=0.5)
    assert r[0] + free[0] > 2.5  # the free step crosses r1's bound
    clipped, _ = step_within(r, free, problem)
    dr, lam, held = bounded_step_in_box(W, e, problem, r, radius=0.5)
    assert held == [0] and dr[0] == 0.0 and lam is None
    # r2 alone: the least-squares change of r2 for e with r1 fixed
    expect = np.linalg.lstsq(W[:, [1]] / tol[:, None], e / tol, rcond=None)[0][0]
    assert dr[1] == pytest.approx(expect)
    left = lambda d: float(np.linalg.norm((e - W @ d) / tol))  # noqa: E731
    assert left(dr) < left(clipped - r)
    # inside the box it is the bounded step itself
    inside, lam2, none = bounded_step_in_box(W, e, problem, np.ones(2), radius=0.5)
    assert none == [] and np.array_equal(inside, bounded_step(W, e, tol, radius=0.5)[0])


def test_a_cost_that_rises_halves_the_step_size_and_says_so() -> None:
    problem = Problem(start=np.ones(2), target=np.zeros(2), tolerance=np.ones(2),
                      max_change=0.5, names=("r3", "r4"))
    learner = NewtonLearner(problem)
    learner.step = 1
    step = newton_step(np.array([[1.0, 1.05], [1.0, 1.0]]),
                       np.array([[1.0, 1.05], [1.0, 1.0]]), problem.target)
    learner._within_radius(step, np.array([1.0, 1.0]))
    learner._within_radius(step, np.array([2.0, 2.0]))  # the cost rose
    assert learner.radius == 0.25
    assert "the cost rose from 1 to 2; a step now moves a coefficient at most 0.25" in \
        learner.notes[-2]


def test_cost_is_the_root_mean_square_of_errors_in_tolerances() -> None:
    problem = Problem(start=np.ones(2), target=np.array([0.0, 1.0]),
                      tolerance=np.array([0.5, 0.1]))
    # errors of 1 and 3 tolerances: sqrt((1 + 9) / 2)
    assert problem.cost(np.array([0.5, 1.3])) == pytest.approx(np.sqrt(5.0))
    assert problem.cost(np.array([np.nan, 1.0])) == float("inf")
