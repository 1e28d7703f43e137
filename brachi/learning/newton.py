"""The paper's learning rule (Kajima et al. 2003, Eqs. 5-11), on plain math.

Near the current point performance is taken as linear through the origin, p = W r. One step
runs n trials: r and n - 1 neighbours, each r plus alpha on one coefficient (the first n - 1
coefficients in order: Eqs. 14-18 list five perturbed vectors for six coefficients). Then
R = [r, r', ...], P = [p, p', ...], W = P R^-1, dr = W^-1 e with e = p* - p, r <- r + dr.

The learner sees only a function from coefficients to a performance vector: `NewtonLearner`
is the rule behind the ask/tell interface of `brachi.learning.base`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from brachi.learning.base import Point, Problem, solve_step, step_within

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
    dr = solve_step(W, e)
    return NewtonStep(R=R, P=P, W=W, dr=dr, condition=float(cond_w))


def damped_step(R: np.ndarray, P: np.ndarray, target: np.ndarray,
                damping: float = 1e-3) -> np.ndarray:
    """A Levenberg-style step for when W is ill-conditioned: the least-squares solution of
    W dr = e damped by `damping` times W's largest singular value squared."""
    W = P @ np.linalg.pinv(R)
    e = target - P[:, 0]
    lam = damping * float(np.linalg.norm(W, 2)) ** 2
    return np.linalg.solve(W.T @ W + lam * np.eye(W.shape[1]), W.T @ e)


def bounded_step(W: np.ndarray, e: np.ndarray, tolerance: np.ndarray,
                 radius: float) -> tuple[np.ndarray, float | None]:
    """The step the rail takes when W^-1 e would move a coefficient more than `radius`.

    Scaling that step down keeps its direction, which near a weak direction of W is mostly
    the weak direction: the step shrinks to almost nothing and the errors W can fix stay.
    Instead: the Levenberg-Marquardt step on the errors in tolerances, (A'A + lam I)^-1 A'b
    with A = W / tol, b = e / tol, its damping lam found by bisection so the largest change
    is `radius` (a trust region in the max norm). Returns dr and lam as a fraction of
    |A|^2 (None when the Newton step fits and is returned as is).
    """
    A = W / tolerance[:, None]
    b = e / tolerance
    dr = np.linalg.lstsq(A, b, rcond=None)[0]
    if float(np.max(np.abs(dr))) <= radius:
        return dr, None
    scale = float(np.linalg.norm(A, 2)) ** 2
    gram, rhs, eye = A.T @ A, A.T @ b, np.eye(A.shape[1])
    low, high = 1e-12, 1e3  # lam / |A|^2: the step's peak change falls as lam grows
    for _ in range(60):
        mid = math.sqrt(low * high)
        peak = float(np.max(np.abs(np.linalg.solve(gram + mid * scale * eye, rhs))))
        low, high = (mid, high) if peak > radius else (low, mid)
    return np.linalg.solve(gram + high * scale * eye, rhs), high


def bounded_step_in_box(W: np.ndarray, e: np.ndarray, problem: Problem, r: np.ndarray,
                        radius: float) -> tuple[np.ndarray, float | None, list[int]]:
    """`bounded_step` from r with the bounds inside the solve (an active set).

    Clipping r + dr to the bounds after the solve keeps the other coefficients' changes,
    which were chosen together with the clipped one's full change: what they were to
    compensate does not happen. Instead a coefficient the step would take past its bound is
    held at that bound, its move there counted in the error, and the step is solved again
    for the free coefficients; until no free one crosses. Returns dr (r + dr inside the
    bounds), the damping of the last solve (None: the Newton step fitted) and the indices
    held at a bound (none: the same step as `bounded_step`).
    """
    low, high = (np.broadcast_to(np.asarray(b, float), r.shape) for b in problem.bounds)
    dr = np.zeros(r.size)
    held: list[int] = []
    lam = None
    while len(held) < r.size:
        free = [j for j in range(r.size) if j not in held]
        rest = e - W[:, held] @ dr[held]
        d_free, lam = bounded_step(W[:, free], rest, problem.tolerance, radius)
        crossed = [(j, d) for j, d in zip(free, d_free, strict=True)
                   if not low[j] <= r[j] + d <= high[j]]
        if not crossed:
            dr[free] = d_free
            break
        for j, d in crossed:
            bound = high[j] if r[j] + d > high[j] else low[j]
            dr[j] = bound - r[j]
            while not low[j] <= r[j] + dr[j] <= high[j]:  # rounding: r + dr inside
                dr[j] = np.nextafter(dr[j], 0.0)
            held.append(j)
    return dr, lam, sorted(held)


class ProbeBatch:
    """The paper's trials around r: r itself, then r + alpha e_j for j < n - 1 (Eqs. 7, 14-18).

    A probe whose trial failed is asked for again with half its offset (alpha / 2, then
    alpha / 4); a probe that failed `retries` + 1 times is dropped. When the trial at r
    failed, `current_failed` is set and the batch is over (the loop runs no probe after it).
    """

    def __init__(self, r: np.ndarray, problem: Problem, step: int, retries: int = 2) -> None:
        self.r = np.asarray(r, float).copy()
        self.problem, self.step, self.retries = problem, step, retries
        self.offset = dict.fromkeys(range(r.size - 1), problem.alpha)
        self.failed: dict[int, int] = {}  # probe -> failed trials so far
        self.again: list[int] = []  # probes to run again
        self.p0: np.ndarray | None = None
        self.columns: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.dropped: list[int] = []
        self.current_failed = False
        self.notes: list[str] = []
        self._asked: list[int | None] = []  # None: r; j: probe j

    def points(self) -> list[Point]:
        """What to run next: r and every probe first, then the probes to run again."""
        if not self._asked:
            self._asked = [None, *self.offset]
        else:
            self._asked = list(self.again)
            self.again = []
        return [Point(self.r.copy(), "current") if j is None else
                Point(self._probe(j), "probe", j) for j in self._asked]

    def tell(self, performances: Sequence[np.ndarray]) -> None:
        """Performances of the points last asked for, in order (a prefix when r failed)."""
        for j, p in zip(self._asked, performances, strict=False):
            p = np.asarray(p, float)
            finite = bool(np.all(np.isfinite(p)))
            if j is None:
                if not finite:
                    self.current_failed = True
                    return
                self.p0 = p
            elif finite:
                self.columns[j] = (self._probe(j), p)
            else:
                self.failed[j] = self.failed.get(j, 0) + 1
                name = self.problem.name(j)
                if self.failed[j] > self.retries:
                    self.dropped.append(j)
                    self.notes.append(f"step {self.step}: the probe of {name} failed "
                                      f"{self.failed[j]} times; left out of W")
                else:
                    self.offset[j] /= 2
                    self.again.append(j)
                    self.notes.append(f"step {self.step}: the probe of {name} failed; "
                                      f"running it again with half the offset "
                                      f"({self.offset[j]:g})")

    @property
    def complete(self) -> bool:
        """r and every probe measured (or dropped)."""
        return self.p0 is not None and not self.again

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """R and P: r and the measured probes as columns, r first."""
        order = sorted(self.columns)
        R = np.column_stack([self.r, *(self.columns[j][0] for j in order)])
        P = np.column_stack([self.p0, *(self.columns[j][1] for j in order)])
        return R, P

    def _probe(self, j: int) -> np.ndarray:
        x = self.r.copy()
        x[j] += self.offset[j]
        return x


class NewtonLearner:
    """The paper's rule: each step proposes r and its n - 1 probes, then moves r by W^-1 e.

    Safety rails: a step that would move a coefficient more than max_change (less after
    the cost rose: `_within_radius`) is replaced by the damped step of that size, r stays
    inside the bounds (a coefficient the step would take past its bound is held there and
    the step solved again for the others: `bounded_step_in_box`; the paper's step as it is
    when it crosses none), and a damped least-squares step replaces W^-1 e when R or W is
    ill-conditioned (a note says so). Failed trials: a failed probe is run again with half
    its offset, twice at most, then left out (W from the other trials, a damped
    least-squares step); when the trial at r fails, r goes back to the previous step's point
    plus half the step taken from it (the start point has nothing to go back to: the
    learner stops). Each recovery adds a note.
    """

    name = "newton"

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.r = problem.start.astype(float).copy()
        self.previous: np.ndarray | None = None  # the last point whose batch completed
        self.previous_step = 0  # ... and its step
        self.fraction = 1.0  # of the step taken from it that r is now
        self.batch: ProbeBatch | None = None
        self.step = 0
        self.notes: list[str] = []
        self.stopped: str | None = None
        self.radius = problem.max_change  # the largest change a step may make
        self.last_cost: float | None = None  # the cost at the last step's current point

    @property
    def estimate(self) -> np.ndarray:
        return self.r.copy()

    def propose(self) -> list[Point]:
        if self.stopped:
            return []
        if self.batch is None:
            self.step += 1
            self.batch = ProbeBatch(self.r, self.problem, self.step)
        return self.batch.points()

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        batch = self.batch
        batch.tell(performances)
        self.notes.extend(batch.notes)
        batch.notes.clear()
        if batch.current_failed:
            self.batch = None
            if self.previous is None:
                self.stopped = (f"step {self.step}: the trial at the start point failed; "
                                "nothing to go back to")
                return
            self.r = self.previous + 0.5 * (self.r - self.previous)
            self.fraction /= 2
            self.notes.append(f"step {self.step}: the trial at the current point failed; "
                              f"next: step {self.previous_step}'s point plus "
                              f"{self.fraction:g} x the step taken from it")
            return
        if not batch.complete:
            return  # failed probes run again first
        self.batch = None
        R, P = batch.matrices()
        target = self.problem.target
        if batch.dropped:
            dr = damped_step(R, P, target)
            self.notes.append(f"step {self.step}: W from {R.shape[1]} of {R.shape[0]} "
                              "trials; took a damped least-squares step")
        else:
            try:
                step = newton_step(R, P, target)
            except SingularStep as err:
                dr = damped_step(R, P, target)
                self.notes.append(f"step {self.step}: {err}; took a damped least-squares "
                                  "step instead")
            else:
                dr = self._within_radius(step, P[:, 0])
        self.previous, self.previous_step, self.fraction = self.r.copy(), self.step, 1.0
        self.r, acted = step_within(self.r, dr, self.problem)
        self.notes.extend(f"step {self.step}: {line}" for line in acted)

    def _within_radius(self, step: NewtonStep, p: np.ndarray) -> np.ndarray:
        """W^-1 e when it moves no coefficient more than the radius and leaves r + dr inside
        the bounds, else `bounded_step_in_box`.

        The radius starts at max_change; it halves when the current point's cost rose since
        the last step (the linear model was trusted too far) and doubles back after a fall.
        """
        problem = self.problem
        cost = problem.cost(p)
        if self.last_cost is not None:
            if cost > self.last_cost:
                self.radius /= 2
                self.notes.append(f"step {self.step}: the cost rose from {self.last_cost:.3g} "
                                  f"to {cost:.3g}; a step now moves a coefficient at most "
                                  f"{self.radius:g}")
            else:
                self.radius = min(problem.max_change, 2 * self.radius)
        self.last_cost = cost
        inside = np.array_equal(problem.clip(self.r + step.dr), self.r + step.dr)
        if float(np.max(np.abs(step.dr))) <= self.radius and inside:
            return step.dr  # the paper's rule as it is
        dr, lam, held = bounded_step_in_box(step.W, problem.target - p, problem, self.r,
                                            self.radius)
        for j in held:
            self.notes.append(f"step {self.step}: the step would take {problem.name(j)} "
                              f"past its bound; held at the bound, the others solved again")
        if lam is not None:
            j = int(np.argmax(np.abs(step.dr)))
            self.notes.append(f"step {self.step}: W^-1 e would move {problem.name(j)} by "
                              f"{step.dr[j]:+.3g}; took the damped step that moves no "
                              f"coefficient more than {self.radius:g} "
                              f"(damping {lam:.3g} |W/tol|^2)")
        return dr
