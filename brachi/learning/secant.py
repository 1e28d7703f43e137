"""A secant learner: the paper's first step, then one trial a step (Broyden's method).

The first batch is the paper's: r and n - 1 probes, W = P R^-1 (through the origin). From
then on each step is one trial: from the best point so far (least squared scaled error of
its mean measured performance, probes included), dr = W^-1 e, with the paper's safety rails;
after it, Broyden's rank-1 update makes W agree with the step actually taken,
W += (dp - W s) s^T / (s^T s). When two steps in a row fail to reduce the error, the secant
is stale: the learner re-probes around the best point, as the paper's rule does (the best
point again and n - 1 probes). Measuring the best point again matters with a noisy tracker: a
point that looked best by luck is averaged back toward its true error instead of holding the
learner in place.

Failed trials: a failed probe is run again with half its offset, twice at most, then left
out (W = P R^+ from the others); a failed step is taken again from the best point at half
the length (halving again while it fails, back to full length after a trial that ran).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learning.base import BestSoFar, Point, Problem, solve_step, step_within
from brachi.learning.newton import ProbeBatch, SingularStep

MAX_CONDITION = 1e8


class BroydenLearner(BestSoFar):
    """Secant learner: n trials to build W, then one trial a step with rank-1 updates."""

    name = "broyden"

    def __init__(self, problem: Problem, stale_after: int = 2) -> None:
        super().__init__(problem)
        self.stale_after = stale_after
        self.seen: dict[bytes, tuple[np.ndarray, list[np.ndarray]]] = {}
        self.best_p: np.ndarray | None = None
        self.W: np.ndarray | None = None
        self.failures = 0
        self.shrink = 1.0  # halves after a non-finite trial, so the next try lands elsewhere
        self.from_x: np.ndarray | None = None
        self.from_p: np.ndarray | None = None
        self.probing = True
        self.batch: ProbeBatch | None = None
        self.steps = 0

    def propose(self) -> list[Point]:
        if self.stopped:
            return []
        if self.probing:
            if self.batch is None:
                self.steps += 1
                self.batch = ProbeBatch(self.best_x, self.problem, self.steps)
            return self.batch.points()
        self.steps += 1
        dr = self._secant_step()
        self.from_x, self.from_p = self.best_x.copy(), self.best_p.copy()
        x, acted = step_within(self.best_x, self.shrink * dr, self.problem)
        self.notes.extend(f"step {self.steps}: {line}" for line in acted)
        return [Point(x, "current")]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        if self.probing:
            self._tell_probes(points, performances)
            return
        x, p = np.asarray(points[0], float), np.asarray(performances[0], float)
        if not np.all(np.isfinite(p)):
            self.shrink *= 0.5
            self.notes.append(f"step {self.steps}: the trial failed; the step from the best "
                              "point halved")
            return
        self.shrink = 1.0
        self.W = broyden_update(self.W, x - self.from_x, p - self.from_p)
        self._record(x, p)
        if np.array_equal(self.best_x, x):
            self.failures = 0
        else:
            self.failures += 1
            if self.failures >= self.stale_after:
                self.probing, self.failures = True, 0

    def _tell_probes(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]
                     ) -> None:
        # the best point ran before, so only the start can fail
        out = take_batch(self, performances, "the start point")
        if out is None:
            return  # failed probes run again first, or the batch failed
        R, P = out
        for x, p in zip(R.T, P.T, strict=True):
            self._record(x.copy(), p.copy())
        self.W = batch_jacobian(R, P)
        self.probing = False

    def _record(self, x: np.ndarray, p: np.ndarray) -> None:
        """Add a measurement; the best point is the one whose mean performance errs least."""
        key = x.tobytes()
        self.seen.setdefault(key, (x.copy(), []))[1].append(p.copy())
        costs = {k: self.problem.cost(np.mean(ps, axis=0)) for k, (_, ps) in self.seen.items()}
        best = min(costs, key=costs.get)
        self.best_x = self.seen[best][0].copy()
        self.best_p = np.mean(self.seen[best][1], axis=0)

    def _secant_step(self) -> np.ndarray:
        e = self.problem.target - self.best_p
        try:
            return _solve(self.W, e)
        except SingularStep as err:
            self.notes.append(f"step {self.steps}: {err}; took a damped least-squares step")
            lam = 1e-3 * float(np.linalg.norm(self.W, 2)) ** 2
            n = self.W.shape[1]
            return np.linalg.solve(self.W.T @ self.W + lam * np.eye(n), self.W.T @ e)


class BatchFailed(Exception):
    """A probe batch that cannot give W: its current trial failed, or its probes are
    degenerate. The message is the learner's stop reason."""


def settle_batch(batch: ProbeBatch, performances: Sequence[np.ndarray], notes: list[str],
                 where: str) -> tuple[np.ndarray, np.ndarray] | None:
    """Give `batch` its performances (its notes go to `notes`): its R and P once complete,
    None while failed probes run again. BatchFailed when it cannot give W; `where` names
    its current point in that message."""
    batch.tell(performances)
    notes.extend(batch.notes)
    batch.notes.clear()
    if batch.current_failed:
        raise BatchFailed(f"step {batch.step}: the trial at {where} failed")
    if not batch.complete:
        return None
    R, P = batch.matrices()
    cond = np.linalg.cond(R)
    if not np.isfinite(cond) or cond > MAX_CONDITION:
        raise BatchFailed(f"step {batch.step}: probes are degenerate (cond {cond:.3g})")
    return R, P


def broyden_update(W: np.ndarray, s: np.ndarray, dp: np.ndarray) -> np.ndarray:
    """Broyden's rank-1 update: the W nearest the old one (Frobenius norm) with W s = dp,
    W + (dp - W s) s^T / (s^T s); W as it is when the step s is zero."""
    ss = float(s @ s)
    return W + np.outer(dp - W @ s, s) / ss if ss > 0 else W


def take_batch(learner, performances: Sequence[np.ndarray],
               where: str) -> tuple[np.ndarray, np.ndarray] | None:
    """`settle_batch` for a learner with `batch`, `notes` and `stopped`: (R, P) once the
    batch is over (its `batch` then None); None while failed probes run again, or when the
    batch failed (its `stopped` then says why)."""
    try:
        out = settle_batch(learner.batch, performances, learner.notes, where)
    except BatchFailed as failed:
        learner.stopped = str(failed)
        return None
    if out is not None:
        learner.batch = None
    return out


def batch_jacobian(R: np.ndarray, P: np.ndarray) -> np.ndarray:
    """W = P R^-1 through the origin (P R^+ when a dropped probe left R with fewer columns)."""
    return P @ (np.linalg.inv(R) if R.shape[0] == R.shape[1] else np.linalg.pinv(R))


def _solve(W: np.ndarray, e: np.ndarray) -> np.ndarray:
    cond = np.linalg.cond(W)
    if not np.isfinite(cond) or cond > MAX_CONDITION:
        raise SingularStep(f"W is ill-conditioned (cond {cond:.3g})")
    return solve_step(W, e)
