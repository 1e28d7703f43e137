"""`damped` given a W measured before with fewer indices than coefficients (a later move of
`brachi learn`, `Problem.jacobian`): it probes only the directions that W responds to, fits
and steps on them, and probes the others when a step fails to lower the error."""

from __future__ import annotations

import numpy as np
import pytest

from brachi.learning import Point, Problem, make_learner
from brachi.learning.loop import drive

N, M = 6, 4
RNG = np.random.default_rng(5)
U, _ = np.linalg.qr(RNG.normal(size=(M, M)))
V, _ = np.linalg.qr(RNG.normal(size=(N, N)))
SV = np.array([10.0, 5.0, 3.0, 0.5])  # 0.5 is below 0.2 of 10: not probed at first
W_TRUE = U @ np.diag(SV) @ V[:, :M].T  # its rows span V's first four columns
OFFSET = RNG.normal(scale=0.3, size=M)
R_STAR = np.full(N, 1.0) + 0.05 * RNG.normal(size=N)


def affine(r: np.ndarray) -> np.ndarray:
    return W_TRUE @ r + OFFSET


def problem(jacobian: np.ndarray | None = W_TRUE, tolerance: float = 1.0) -> Problem:
    return Problem(start=np.ones(N), target=affine(R_STAR), tolerance=np.full(M, tolerance),
                   alpha=0.05, bounds=(0.25, 2.5), max_change=0.5, jacobian=jacobian)


def strong() -> np.ndarray:
    """W_TRUE's right singular vectors of singular value at least 0.2 of the largest."""
    _, sv, vt = np.linalg.svd(W_TRUE)
    return vt[:M][sv >= 0.2 * sv[0]]


def test_the_simplex_probes_only_the_directions_the_given_w_responds_to() -> None:
    learner = make_learner("damped", problem())
    batch = learner.propose()
    assert [p.role for p in batch] == ["current", "probe", "probe", "probe"]
    assert all(p.coefficient is None for p in batch[1:])
    steps = np.array([p.x - batch[0].x for p in batch[1:]])
    np.testing.assert_allclose(np.linalg.norm(steps, axis=1), 0.05)
    # the same directions as W's three strong ones, up to sign
    np.testing.assert_allclose(np.abs(steps @ strong().T) / 0.05, np.eye(3), atol=1e-12)
    learner.tell([p.x for p in batch], [affine(p.x) for p in batch])
    W, c = learner.model()  # exact on the directions probed, nothing elsewhere
    B = strong().T
    np.testing.assert_allclose(W, W_TRUE @ B @ B.T, atol=1e-9)
    (step,) = learner.propose()
    assert step.role == "current"
    np.testing.assert_allclose(step.x - batch[0].x, B @ B.T @ (step.x - batch[0].x),
                               atol=1e-12)  # the step stays on them
    np.testing.assert_allclose(learner.W, W)


def test_a_step_that_does_not_lower_the_error_probes_the_other_directions() -> None:
    learner = make_learner("damped", problem())
    batch = learner.propose()
    learner.tell([p.x for p in batch], [affine(p.x) for p in batch])
    (step,) = learner.propose()
    learner.tell([step.x], [affine(step.x) + 50.0])  # worse than the best trial
    widen = learner.propose()
    assert [p.role for p in widen] == ["probe"] * (N - 3)
    assert [n for n in learner.notes if "did not lower" in n] == [
        "step 2: the step did not lower the error; probed the 3 other directions around the "
        "best trial (the last move's W responds little to them)"]
    best = batch[int(np.argmin([learner.problem.cost(affine(p.x)) for p in batch]))].x
    around = np.array([p.x - best for p in widen])
    np.testing.assert_allclose(around @ strong().T, 0, atol=1e-12)  # the other ones
    learner.tell([p.x for p in widen], [affine(p.x) for p in widen])
    learner.xs[4], learner.ps[4] = step.x, affine(step.x)  # the worse trial, made true again
    W, c = learner.model()  # every direction probed: the full fit
    np.testing.assert_allclose(W, W_TRUE, atol=1e-8)
    np.testing.assert_allclose(c, OFFSET, atol=1e-8)


@pytest.mark.parametrize("jacobian", [None, np.ones((M, N)) * np.nan, np.ones((N, N))])
def test_without_a_usable_w_the_simplex_is_one_probe_a_coefficient(jacobian) -> None:
    learner = make_learner("damped", problem(jacobian))
    batch = learner.propose()
    assert [p.coefficient for p in batch[1:]] == list(range(N))
    assert learner.W is None


def test_given_w_a_first_step_costs_fewer_trials_than_the_full_simplex() -> None:
    def run(jacobian):
        prob = problem(jacobian, tolerance=0.05)
        learner = make_learner("damped", prob)

        def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
            p = affine(point.x)
            return p, bool(np.all(np.abs(p - prob.target) < prob.tolerance))

        return drive(learner, evaluate, 60), learner

    full, _ = run(None)
    sub, learner = run(W_TRUE)
    assert full.success and sub.success
    assert sub.n_trials < full.n_trials
    assert sub.n_trials == 1 + 3 + 1  # the start, three probes, one step
    assert not learner.notes


def test_a_later_move_is_given_the_last_w_at_its_first_attempt_of_a_new_geometry() -> None:
    from brachi.learning.moves import SAME, carried

    W = np.ones((M, N))
    assert carried(W, "damped", "the move before", []) is W
    assert carried(W, "damped", SAME, []) is None  # the full simplex on a uniform ladder
    assert carried(W, "jacobian", SAME, []) is W  # jacobian keeps its W from move to move
    assert carried(W, "damped", "the move before", ["an attempt"]) is None  # a fresh W
    assert carried(None, "damped", "the move before", []) is None


def test_a_damping_shrunk_to_nothing_takes_the_least_norm_step() -> None:
    """After many steps that each lowered the error lambda is tiny; with fewer indices than
    coefficients J'J + lambda I is then singular: the step is its limit, J's least-norm
    solution, with a note (it used to raise numpy's LinAlgError out of `brachi learn`)."""
    learner = make_learner("damped", problem(jacobian=None))
    learner.lam = learner.lam0 = 0.0
    W = np.hstack([W_TRUE[:, :M], np.zeros((M, N - M))])  # two coefficients it ignores
    e = np.arange(1.0, M + 1)
    step = learner._damped_step(W, e)
    assert np.allclose(step, np.linalg.lstsq(W, e, rcond=None)[0])
    assert np.allclose(W @ step, e) and step[M:] == pytest.approx(0.0)
    assert len(learner.notes) == 1 and "least-norm" in learner.notes[0]
