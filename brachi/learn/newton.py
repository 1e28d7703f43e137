"""The paper's learning rule (Kajima et al. 2003, Eqs. 5-11), on plain math.

Near the current point performance is taken as linear through the origin, p = W r. One step
runs n trials: r and n - 1 neighbours, each r plus alpha on one coefficient (the first n - 1
coefficients in order: Eqs. 14-18 list five perturbed vectors for six coefficients). Then
R = [r, r', ...], P = [p, p', ...], W = P R^-1, dr = W^-1 e with e = p* - p, r <- r + dr.

The learner sees only a function from coefficients to a performance vector: `NewtonLearner`
is the rule behind the ask/tell interface of `brachi.learn.base`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from brachi.learn.base import Point, Problem, step_within

Evaluate = Callable[[np.ndarray], np.ndarray]


class SingularStep(ValueError):
    """W could not be inverted well enough to take a step."""


@dataclass(frozen=True)
class NewtonStep:
    """One step: the trial points (columns of R), their performance (columns of P), W, dr."""

    R: np.ndarray
    P: np.ndarray
    W: np.ndarray
    dr: np.ndarray
    condition: float


def probe_points(r: np.ndarray, alpha: float) -> np.ndarray:
    """R = [r, r + alpha e_1, ..., r + alpha e_(n-1)] as columns (Eqs. 7, 14-18)."""
    n = r.size
    R = np.repeat(r[:, None], n, axis=1)
    for j in range(1, n):
        R[j - 1, j] += alpha
    return R


def newton_step(R: np.ndarray, P: np.ndarray, target: np.ndarray,
                max_condition: float = 1e8) -> NewtonStep:
    """Eqs. 9-10 from the trial matrix R and performance matrix P (columns = trials).

    The error is taken at the first column (the current point r). Raises SingularStep when R
    or W is too ill-conditioned to invert.
    """
    cond_r = np.linalg.cond(R)
    if not np.isfinite(cond_r) or cond_r > max_condition:
        raise SingularStep(f"R is ill-conditioned (cond {cond_r:.3g})")
    W = P @ np.linalg.inv(R)
    cond_w = np.linalg.cond(W)
    if not np.isfinite(cond_w) or cond_w > max_condition:
        raise SingularStep(f"W is ill-conditioned (cond {cond_w:.3g})")
    e = target - P[:, 0]
    dr = np.linalg.solve(W, e)
    return NewtonStep(R=R, P=P, W=W, dr=dr, condition=float(cond_w))


def clamp_step(dr: np.ndarray, max_change: float) -> np.ndarray:
    """Scale dr down (keeping its direction) so no component exceeds max_change."""
    peak = float(np.max(np.abs(dr))) if dr.size else 0.0
    return dr if peak <= max_change else dr * (max_change / peak)


def damped_step(R: np.ndarray, P: np.ndarray, target: np.ndarray,
                damping: float = 1e-3) -> np.ndarray:
    """A Levenberg-style step for when W is ill-conditioned: the least-squares solution of
    W dr = e damped by `damping` times W's largest singular value squared."""
    W = P @ np.linalg.pinv(R)
    e = target - P[:, 0]
    lam = damping * float(np.linalg.norm(W, 2)) ** 2
    return np.linalg.solve(W.T @ W + lam * np.eye(W.shape[1]), W.T @ e)


class NewtonLearner:
    """The paper's rule: each step proposes r and its n - 1 probes, then moves r by W^-1 e.

    Safety rails: the step is scaled so no coefficient moves more than max_change, r stays
    inside the bounds, and a damped least-squares step replaces W^-1 e when R or W is
    ill-conditioned (a note says so). A batch with a non-finite performance stops it.
    """

    name = "newton"

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.r = problem.start.astype(float).copy()
        self.step = 0
        self.notes: list[str] = []
        self.stopped: str | None = None

    @property
    def estimate(self) -> np.ndarray:
        return self.r.copy()

    def propose(self) -> list[Point]:
        if self.stopped:
            return []
        self.step += 1
        R = probe_points(self.r, self.problem.alpha)
        return [Point(R[:, 0], "current")] + [
            Point(R[:, j], "probe", j - 1) for j in range(1, R.shape[1])]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        R = np.column_stack(points)
        P = np.column_stack(performances)
        if not np.all(np.isfinite(P)):
            self.stopped = (f"step {self.step}: a trial failed, no finite performance to "
                            "learn from")
            return
        target = self.problem.target
        try:
            dr = newton_step(R, P, target).dr
        except SingularStep as err:
            dr = damped_step(R, P, target)
            self.notes.append(f"step {self.step}: {err}; took a damped least-squares step "
                              "instead")
        self.r = step_within(self.r, dr, self.problem)
