"""A learner that keeps the Jacobian it measured: the paper's first step, then one trial a step.

The paper's rule spends n trials on every step to measure W again. Near the answer W hardly
changes, so this learner measures it once and keeps it, as the fixed-Jacobian Newton update
for robot juggling does (Ploeger and Peters), correcting it from every trial it runs:

- first: the paper's batch around the start (`ProbeBatch`: r and n - 1 probes),
  W = P R^-1 through the origin; or, given `Problem.jacobian` (another move's W), the start
  point alone, W kept;
- then every step is ONE trial from the best point r (role "current"):
  dr = `bounded_step_in_box(W, e, problem, r, radius)` with e = p* - p(r), the Newton step
  W^-1 e when it moves no coefficient more than the radius (max_change at first), else the
  Levenberg-Marquardt step of that size; a coefficient the step would take past its bound is
  held at the bound and the step solved again for the others (clipping afterwards would keep
  the others' changes, chosen as if the clipped one had moved: at +15 % bar spacing `t3`
  sits at its lower bound and every clipped step missed). After the trial, Broyden's rank-1
  update makes W agree with the step taken (`secant.broyden_update`);
- fallback: a step whose cost (`Problem.cost`) is not below the best point's is a model that
  no longer holds. The learner measures a fresh W around the best point (a new `ProbeBatch`
  there) and halves the radius, so that the step from an unchanged point and an unchanged W
  is not the same miss again. The batch's trial at the best point replaces its earlier
  measurement: W = P R^-1 fits that trial, and a point that looked best by a lucky tracker
  reading (or before the robot changed) is judged again. A step that lowers the cost becomes
  the best point and doubles the radius back, up to max_change.

The best point is the current point (a batch's r or a step) of least cost as last measured;
probes are measurements around it, not candidates. On a linear map
p = W r the first step is exact: n + 1 trials. Failed trials: a failed probe is run again with
half its offset (twice at most, then W = P R^+ from the others); a failed step (no finite
performance) is taken again from the best point with half the radius, W kept. Every fallback,
every damped step and every bound that acted is a line of `notes`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learning.base import BestSoFar, Point, Problem, step_within
from brachi.learning.newton import ProbeBatch, bounded_step_in_box
from brachi.learning.secant import batch_jacobian, broyden_update, take_batch


class JacobianLearner(BestSoFar):
    """The paper's W measured once and kept (Broyden-updated); one trial a step; a fresh W
    around the best point when a step fails to lower the cost."""

    name = "jacobian"

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem)
        self.best_p: np.ndarray | None = None  # the best point's last measured performance
        self.W: np.ndarray | None = None
        self.batch: ProbeBatch | None = ProbeBatch(self.best_x, problem, 1)
        if problem.jacobian is not None:  # the start point is measured alone first
            self.W, self.batch = np.array(problem.jacobian, float), None
        self.radius = problem.max_change
        self.steps = 1
        self.fallbacks = 0
        self.from_x: np.ndarray | None = None  # the best point the pending step left from

    def propose(self) -> list[Point]:
        if self.stopped:
            return []
        if self.batch is not None:
            return self.batch.points()
        if self.best_p is None:  # a W given: the start point first, as step 1
            return [Point(self.best_x.copy(), "current")]
        self.steps += 1
        e = self.problem.target - self.best_p
        dr, lam, held = bounded_step_in_box(self.W, e, self.problem, self.best_x,
                                            self.radius)
        if lam is not None:
            self.notes.append(f"step {self.steps}: W^-1 e would move a coefficient more than "
                              f"{self.radius:g}; took the damped step that moves none more "
                              f"(damping {lam:.3g} |W/tol|^2)")
        for j in held:
            self.notes.append(f"step {self.steps}: the step would take {self.problem.name(j)} "
                              f"past its bound; held at the bound, the others solved again")
        x, acted = step_within(self.best_x, dr, self.problem)
        self.notes.extend(f"step {self.steps}: {line}" for line in acted)
        if np.array_equal(x, self.best_x):
            self.stopped = f"step {self.steps}: the bounds leave no step from the best point"
            return []
        self.from_x = self.best_x.copy()
        return [Point(x, "current")]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        if self.batch is not None:
            self._tell_batch(performances)
            return
        x, p = np.asarray(points[0], float), np.asarray(performances[0], float)
        if self.best_p is None:
            if not np.all(np.isfinite(p)):
                self.stopped = "step 1: the trial at the start point failed"
                return
            self.best_p, self.best_cost = p.copy(), self.problem.cost(p)
            return
        if not np.all(np.isfinite(p)):
            self.radius /= 2
            self.notes.append(f"step {self.steps}: the trial failed; the next step from the "
                              f"best point moves a coefficient at most {self.radius:g}")
            return
        self.W = broyden_update(self.W, x - self.from_x, p - self.best_p)
        cost = self.problem.cost(p)
        if cost < self.best_cost:
            self.best_x, self.best_cost, self.best_p = x.copy(), cost, p.copy()
            self.radius = min(self.problem.max_change, 2 * self.radius)
            return
        self.fallbacks += 1
        self.radius /= 2
        self.notes.append(f"step {self.steps}: the cost {cost:.3g} is not below the best "
                          f"point's {self.best_cost:.3g}; fallback {self.fallbacks}: a fresh "
                          f"W around the best point, steps at most {self.radius:g}")
        self.steps += 1
        self.batch = ProbeBatch(self.best_x, self.problem, self.steps)

    def _tell_batch(self, performances: Sequence[np.ndarray]) -> None:
        batch = self.batch
        where = "the start point" if self.best_p is None else "the best point, measured again,"
        out = take_batch(self, performances, where)
        if out is None:
            return  # failed probes run again first, or the batch failed
        R, P = out
        self.W = batch_jacobian(R, P)
        self.best_p = batch.p0.copy()
        self.best_cost = self.problem.cost(self.best_p)
