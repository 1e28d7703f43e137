"""Affine-model learners: p = W r + c fitted by least squares over every trial so far.

The first batch is a simplex of n + 1 trials: r and r + alpha on each coefficient in turn
(r - alpha when only that keeps it within its bounds, a timing's window included; all n,
unlike the paper's n - 1: an affine model has n + 1 unknowns per index). Then each
step is one trial. The step starts from the best trial so far (least sum of squared scaled
errors), takes the error measured there, e = p* - p_best, and uses the fitted slope W:

- `affine`: dr solves W dr = e (the paper's safety rails; damped least squares when W is
  ill-conditioned);
- `damped` (Levenberg-Marquardt): dr minimises |S (W dr - e)|^2 + lambda |dr|^2 with
  S = diag(1 / tolerance). lambda starts at `mu` times the largest squared singular value of
  S W, grows x4 when a step makes the error worse and shrinks /3 when it makes it better. It
  grows to at most 4^3 times its start: with a noisy tracker a lucky best trial would
  otherwise make every later step look worse and shrink the steps to nothing. After many
  steps that each lowered the error, lambda can fall below the rounding of J'J, which is
  singular with fewer indices than coefficients: the step is then its limit, the least-norm
  solution of S W dr = S e (a note).

`damped` given a W measured before (`Problem.jacobian`: in `brachi learn`'s later moves, the
fit of the last move learned) with fewer indices than coefficients probes only the
directions that W responds to: its right singular vectors (W scaled by the tolerances) whose
singular value is at least `span` (0.2) of the largest, the directions a damped step moves
at least 80 % of the way along (sigma^2 / (sigma^2 + lambda) with lambda's start). The
simplex is then the start and one probe a direction (1 or 2 of them on irregular.yaml,
against n), the fit lives on the directions probed (W = A B^T, B their orthonormal basis;
what a trial moved off them, a bound's clip, is not fitted) and so do the steps (a W fitted
so has rank k: the next move given it probes at most those k directions at first). The
first step that does not lower the error probes the other directions around the best trial
(a note) and the fit covers all n from then on. Without such a W, or with as many indices
as coefficients, the simplex is the one above.

Told which trials caught and held the bar (`drive` tells `damped` so under the success rule
`catch_and_tolerance`, where a held catch outside tolerance goes on learning), `damped`
after its first held catch also keeps to the catch: a missed bar's indices are read at the
hand's closest approach, a catch's at the catch, so the two lie on branches apart. Then:

- the fit has one more column, held or not, while its trials have both: the branches share
  the slope W and differ by an offset, and the step, taken from the best trial's error, uses
  the slope alone (without it, a missed trial next to a held one reads as a steep W and the
  steps shrink to nothing: side-hand continuous move 1 ran 58 steps within 1e-3 of its best);
- a step whose trial missed the bar makes the next step from the best trial half as long
  (halving while they miss, full length again after a held one).

Held or not, after RESTART_AFTER steps in a row that did not lower the error `damped` probes
every coefficient around the best trial (alpha each) and fits only that trial, the best and
the trials from there on (a note): the fit of all trials is then no longer a local model.
Once per best trial; a step that would land within alpha / 10 of a trial already run restarts
so too, or, when this best trial had its restart, stops the learner after a held catch (a
note): the move's next attempt takes over (`brachi.learning.moves`). Before any held catch,
where a fit over far trials can settle on a point it keeps proposing (each step a trial at the
same place), the landing check waits for a step that did not lower the error (steps that do
lower it may shrink as they converge), and after the restart the steps go on.

Noise averages out as trials accumulate: the fit uses all of them. A failed trial (no
finite performance) is left out of the fit; after a failed step the next one from the best
trial is half as long (halving again while they fail, back to full length after a trial that
ran).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learning.base import Point, Problem, solve_step, step_within
from brachi.learning.secant import MAX_CONDITION

RESTART_AFTER = 3  # steps in a row that did not lower the error
NEAR = 0.1  # of alpha: a step landing this near a trial already run learns nothing new


class AffineLearner:
    """Least-squares affine model over all trials; `damped=True` for the LM variant."""

    def __init__(self, problem: Problem, damped: bool = False, mu: float = 1e-2,
                 grow: float = 4.0, cut: float = 3.0, max_growth: float = 4.0**3,
                 span: float = 0.2) -> None:
        self.problem = problem
        self.span = span
        self.damped = damped
        self.name = "damped" if damped else "affine"
        self.mu, self.grow, self.cut, self.max_growth = mu, grow, cut, max_growth
        self.lam: float | None = None
        self.lam0: float | None = None
        self.xs: list[np.ndarray] = []
        self.ps: list[np.ndarray] = []
        self.best = -1
        self.shrink = 1.0
        self.missed = 1.0  # the step length after the last step's trial missed the bar
        self.steps = 0
        self.notes: list[str] = []
        self.stopped: str | None = None
        self.basis: np.ndarray | None = None  # n x k: the directions probed (given a W)
        self.rest: np.ndarray | None = None  # n x (n - k): the directions not probed yet
        self.widen = False  # probe `rest` next: a step did not lower the error
        self.fitted: np.ndarray | None = None  # W of the fit the last step came from
        self.told_held = damped  # `drive` tells it which trials held (catch_and_tolerance)
        self.held: list[bool] = []  # per trial in xs: caught and held the bar
        self.worse = 0  # steps in a row that did not lower the error
        self.local: int | None = None  # after a restart: the fit's first trial (and the best)
        self.restart = False  # probe around the best trial next
        self.restarted: int | None = None  # the trial last probed around coefficient-wise

    @property
    def W(self) -> np.ndarray | None:
        """W (indices x coefficients) of the fit the last step came from; None before one."""
        return None if self.fitted is None else self.fitted.copy()

    @property
    def estimate(self) -> np.ndarray:
        return (self.xs[self.best] if self.best >= 0 else self.problem.start).copy()

    def propose(self) -> list[Point]:
        if self.widen:  # probes alone: the step they follow goes on (`drive` counts so too)
            self.widen = False
            x, rest = self.xs[self.best], self.rest
            self.basis, self.rest = np.column_stack([self.basis, rest]), None
            self.notes.append(
                f"step {self.steps}: the step did not lower the error; probed the "
                f"{rest.shape[1]} other direction{'s' if rest.shape[1] > 1 else ''} around "
                "the best trial (the last move's W responds little to them)")
            return [Point(self._probe(x, v), "probe") for v in rest.T]
        if self.restart:
            return self._restart()
        self.steps += 1
        if not self.xs:
            r = self.problem.start.astype(float)
            if self.damped and self._directions():
                return [Point(r.copy(), "current"),
                        *(Point(self._probe(r, v), "probe") for v in self.basis.T)]
            self.restarted = 0  # the simplex probed every coefficient around the start
            return [Point(r.copy(), "current"), *(
                Point(self._probe(r, np.eye(r.size)[j]), "probe", j) for j in range(r.size))]
        W, _ = self.model()
        self.fitted = W
        x = self.xs[self.best]
        e = self.problem.target - self.ps[self.best]
        if self.damped:
            dr = self._damped_step(W, e)
        else:
            dr, note = newton_step(W, e)
            self.notes.extend([f"step {self.steps}: {note}"] if note else [])
        x, acted = step_within(x, self.shrink * dr, self.problem)
        self.notes.extend(f"step {self.steps}: {line}" for line in acted)
        if self.damped and (any(self.held) or self.worse):
            near = float(np.min(np.max(np.abs(np.array(self.xs) - x), axis=1)))
            if near < NEAR * self.problem.alpha:
                if self.restarted != self.best:
                    self.steps -= 1  # the probes continue the step before
                    return self._restart(f"the step would land {near:.2g} from a trial "
                                         "already run")
                if any(self.held):  # a catch to keep to: the attempt ends (else steps go on)
                    self.stopped = (f"step {self.steps}: the step would land {near:.2g} from "
                                    "a trial already run, after a restart around the same "
                                    "best trial")
                    self.notes.append(self.stopped)
                    return []
        return [Point(x, "current")]

    def _restart(self, why: str = "") -> list[Point]:
        """Probes of every coefficient around the best trial; the fit from them on."""
        self.restart = False
        x = self.xs[self.best]
        self.restarted, self.local, self.lam, self.worse = self.best, len(self.xs), None, 0
        why = why or f"{RESTART_AFTER} steps in a row did not lower the error"
        self.notes.append(f"step {self.steps}: {why}; probed every "
                          "coefficient around the best trial and fit the trials from there on")
        return [Point(self._probe(x, v), "probe", j) for j, v in enumerate(np.eye(x.size))]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray],
             held: Sequence[bool] | None = None) -> None:
        """held: which of the trials caught and held the bar (None: not told)."""
        before = self.problem.cost(self.ps[self.best]) if self.best >= 0 else float("inf")
        failed = 0
        held = [False] * len(points) if held is None else [bool(h) for h in held]
        for x, p, h in zip(points, performances, held, strict=True):
            if np.all(np.isfinite(p)):  # a failed trial teaches the fit nothing
                self.xs.append(np.asarray(x, float).copy())
                self.ps.append(np.asarray(p, float).copy())
                self.held.append(h)
            else:
                failed += 1
        if not self.xs:
            self.stopped = f"step {self.steps}: no trial with a finite performance"
            return
        if failed and len(points) == 1:
            self.shrink *= 0.5
            self.notes.append(f"step {self.steps}: the trial failed; the next step from the "
                              "best trial is half as long")
            return
        if failed:
            self.notes.append(f"step {self.steps}: {failed} of {len(points)} trials failed; "
                              "left out of the fit")
        self.shrink = 1.0
        costs = [self.problem.cost(p) for p in self.ps]
        self.best = int(np.argmin(costs))
        if self.damped and self.lam is not None and len(points) == 1:
            better = costs[self.best] < before
            lam = self.lam / self.cut if better else self.lam * self.grow
            self.lam = min(lam, self.lam0 * self.max_growth)
            self.widen = not better and self.rest is not None
            self.worse = 0 if better else self.worse + 1
            if any(self.held):  # keeping to the catch (see the module's docstring)
                if not held[0]:
                    self.shrink = 0.5 * self.missed
                self.missed = self.shrink if not held[0] else 1.0
            self.restart = (not self.widen and self.worse >= RESTART_AFTER
                            and self.restarted != self.best)

    def _directions(self) -> bool:
        """Set `basis` and `rest` from the problem's W measured before, when it has fewer
        indices m than coefficients n: its right singular vectors (W scaled by the
        tolerances) of singular value at least `span` of the largest, and the others, each
        with its largest component positive. False (nothing set) without such a W."""
        W = self.problem.jacobian
        m, n = self.problem.target.size, self.problem.n
        if W is None or np.shape(W) != (m, n) or m >= n or not np.all(np.isfinite(W)):
            return False
        _, sv, vt = np.linalg.svd(np.asarray(W, float) / self.problem.tolerance[:, None])
        if not sv[0] > 0:
            return False
        vt = vt * np.where(vt[np.arange(n), np.argmax(np.abs(vt), axis=1)] < 0, -1.0, 1.0
                           )[:, None]
        k = int(np.sum(sv >= self.span * sv[0]))
        self.basis, self.rest = vt[:k].T.copy(), vt[k:].T.copy()
        return True

    def _probe(self, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """r + alpha v, or r - alpha v when only that stays within the bounds."""
        up, down = r + self.problem.alpha * v, r - self.problem.alpha * v
        return down if not _within(up, self.problem) and _within(down, self.problem) else up

    def model(self) -> tuple[np.ndarray, np.ndarray]:
        """W (indices x coefficients) and c of the least-squares fit p = W r + c; while
        only some directions were probed, on them (W = A B^T, B the directions). After a
        restart, of the trial probed around, the best and the trials from the restart on;
        with held and missed trials among them, p = W r + c + d held (c: a missed trial's
        offset)."""
        keep = (np.arange(len(self.xs)) if self.local is None else np.array(sorted(
            {self.restarted, self.best, *range(self.local, len(self.xs))})))
        xs, ps = np.array(self.xs)[keep], np.array(self.ps)[keep]
        held = np.array(self.held, float)[keep]
        branch = [held] if 0 < held.sum() < held.size else []
        if self.basis is not None and self.rest is not None:
            x0 = xs[0]
            k = self.basis.shape[1]
            X = np.column_stack([(xs - x0) @ self.basis, np.ones(len(xs)), *branch])
            theta, *_ = np.linalg.lstsq(X, ps, rcond=None)
            W = theta[:k].T @ self.basis.T
            return W, theta[k] - W @ x0
        n = xs.shape[1]
        X = np.column_stack([xs, np.ones(len(xs)), *branch])
        theta, *_ = np.linalg.lstsq(X, ps, rcond=None)
        return theta[:n].T, theta[n]

    def _damped_step(self, W: np.ndarray, e: np.ndarray) -> np.ndarray:
        J = W / self.problem.tolerance[:, None]
        z = e / self.problem.tolerance
        JtJ = J.T @ J
        if self.lam is None:
            self.lam = self.lam0 = self.mu * float(np.linalg.norm(J, 2)) ** 2
        damped = JtJ + self.lam * np.eye(J.shape[1])
        try:
            return np.linalg.solve(damped, J.T @ z)
        except np.linalg.LinAlgError:  # lambda shrunk below JtJ's rounding (fewer indices
            # than coefficients): the step's limit as lambda -> 0 is the least-norm one
            self.notes.append(f"step {self.steps}: the damping shrank to nothing "
                              f"(lambda {self.lam:.3g}); took the least-norm step")
            return np.linalg.lstsq(J, z, rcond=None)[0]


def _within(r: np.ndarray, problem: Problem) -> bool:
    return bool(np.array_equal(problem.clip(r), r))


def newton_step(W: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, str | None]:
    """The undamped step W dr = e, and a note when W is ill-conditioned and a damped
    least-squares step was taken instead."""
    cond = np.linalg.cond(W)
    if np.isfinite(cond) and cond <= MAX_CONDITION:
        return solve_step(W, e), None
    lam = 1e-3 * float(np.linalg.norm(W, 2)) ** 2
    return (np.linalg.solve(W.T @ W + lam * np.eye(W.shape[1]), W.T @ e),
            f"W is ill-conditioned (cond {cond:.3g}); took a damped least-squares step")
