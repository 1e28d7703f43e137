"""A secant learner: the paper's first step, then one trial a step (Broyden's method).

The first batch is the paper's: r and n - 1 probes, W = P R^-1 (through the origin). From
then on each step is one trial: from the best point so far (least squared scaled error),
dr = W^-1 e, with the paper's safety rails; after it, Broyden's rank-1 update makes W agree
with the step actually taken, W += (dp - W s) s^T / (s^T s). When two steps in a row fail to
reduce the error, the secant is stale: the learner re-probes around the best point (n - 1
probes; the best point's own trial is reused) and starts again from the new W.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learn.base import Point, Problem, step_within
from brachi.learn.newton import SingularStep, probe_points

MAX_CONDITION = 1e8


class BroydenLearner:
    """Secant learner: n trials to build W, then one trial a step with rank-1 updates."""

    name = "broyden"

    def __init__(self, problem: Problem, stale_after: int = 2) -> None:
        self.problem = problem
        self.stale_after = stale_after
        self.best_x = problem.start.astype(float).copy()
        self.best_p: np.ndarray | None = None
        self.best_cost = float("inf")
        self.W: np.ndarray | None = None
        self.failures = 0
        self.shrink = 1.0  # halves after a non-finite trial, so the next try lands elsewhere
        self.from_x: np.ndarray | None = None
        self.from_p: np.ndarray | None = None
        self.probing = True
        self.steps = 0
        self.notes: list[str] = []
        self.stopped: str | None = None

    @property
    def estimate(self) -> np.ndarray:
        return self.best_x.copy()

    def propose(self) -> list[Point]:
        self.steps += 1
        if self.probing:
            R = probe_points(self.best_x, self.problem.alpha)
            probes = [Point(R[:, j], "probe", j - 1) for j in range(1, R.shape[1])]
            if self.best_p is None:
                return [Point(R[:, 0], "current"), *probes]
            return probes
        dr = self._secant_step()
        self.from_x, self.from_p = self.best_x.copy(), self.best_p.copy()
        return [Point(step_within(self.best_x, self.shrink * dr, self.problem), "current")]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        if self.probing:
            self._tell_probes(points, performances)
            return
        x, p = np.asarray(points[0], float), np.asarray(performances[0], float)
        if not np.all(np.isfinite(p)):
            self.shrink *= 0.5
            self.notes.append(f"step {self.steps}: the trial failed; step halved")
            return
        s = x - self.from_x
        if s @ s > 0:
            self.W = self.W + np.outer(p - self.from_p - self.W @ s, s) / (s @ s)
        if self._offer(x, p):
            self.failures = 0
        else:
            self.failures += 1
            if self.failures >= self.stale_after:
                self.probing, self.failures = True, 0

    def _tell_probes(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]
                     ) -> None:
        xs, ps = list(points), list(performances)
        if self.best_p is None:
            self._offer(np.asarray(xs[0], float), np.asarray(ps[0], float))
        else:
            xs, ps = [self.best_x, *xs], [self.best_p, *ps]
        P = np.column_stack(ps)
        if not np.all(np.isfinite(P)):
            self.stopped = f"step {self.steps}: a probe failed, no finite performance"
            return
        R = np.column_stack(xs)
        cond = np.linalg.cond(R)
        if not np.isfinite(cond) or cond > MAX_CONDITION:
            self.stopped = f"step {self.steps}: probes are degenerate (cond {cond:.3g})"
            return
        self.W = P @ np.linalg.inv(R)
        self.probing = False

    def _offer(self, x: np.ndarray, p: np.ndarray) -> bool:
        """Keep (x, p) as the best point if its error is lower; say whether it was."""
        cost = self.problem.cost(p)
        if cost < self.best_cost:
            self.best_x, self.best_p, self.best_cost = x.copy(), p.copy(), cost
            return True
        return False

    def _secant_step(self) -> np.ndarray:
        e = self.problem.target - self.best_p
        try:
            return _solve(self.W, e)
        except SingularStep as err:
            self.notes.append(f"step {self.steps}: {err}; took a damped least-squares step")
            lam = 1e-3 * float(np.linalg.norm(self.W, 2)) ** 2
            n = self.W.shape[1]
            return np.linalg.solve(self.W.T @ self.W + lam * np.eye(n), self.W.T @ e)


def _solve(W: np.ndarray, e: np.ndarray) -> np.ndarray:
    cond = np.linalg.cond(W)
    if not np.isfinite(cond) or cond > MAX_CONDITION:
        raise SingularStep(f"W is ill-conditioned (cond {cond:.3g})")
    return np.linalg.solve(W, e)
