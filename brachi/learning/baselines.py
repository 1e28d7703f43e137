"""Generic optimisers on the same trial function, behind the same interface.

- `cma`: CMA-ES (the `cma` package) minimising the sum of squared scaled errors
  sum(((p - p*) / tolerance)^2). Honest settings: sigma0 = 0.1, the default population
  (4 + 3 ln n, 9 for six coefficients), bounds = learning.bounds (cma's BoundTransform),
  normal samples from a numpy Generator seeded by the problem's seed (no global random
  state). A failed trial (no finite performance) scores FAILED_COST.
- `fdls`: scipy.optimize.least_squares ("trf", bounds = learning.bounds, default
  tolerances) on the residual (p - p*) / tolerance, with a forward-difference Jacobian of
  step alpha (scipy's "2-point" with an absolute step: backwards where a forward step would
  leave the bounds). Residual evaluations are role "current", difference trials "probe". A
  failed trial's residual is FAILED_RESIDUAL in every index.

scipy's solver is not ask/tell, so `FDLSLearner` replays it: each `propose()` reruns
least_squares from the start on the trials measured so far, and stops it at the first point
it asks for that has not run yet. scipy is deterministic, so the replay retraces the same
path; its cost is a few milliseconds of arithmetic per trial.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learning.base import BestSoFar, Point, Problem

SIGMA0 = 0.1
FAILED_COST = 1e6
FAILED_RESIDUAL = 100.0


class CMALearner(BestSoFar):
    """CMA-ES: one generation (popsize trials) a step; every sample is a candidate."""

    name = "cma"

    def __init__(self, problem: Problem, sigma0: float = SIGMA0) -> None:
        import cma

        super().__init__(problem)
        rng = np.random.default_rng(np.random.SeedSequence([problem.seed, 0xC4A]))
        options = {
            "bounds": [np.broadcast_to(b, problem.start.shape).tolist() for b in problem.bounds],
            "seed": np.nan,  # cma then leaves numpy's global state alone
            "randn": lambda lam, n: rng.standard_normal((lam, n)),
            "verbose": -9, "verb_log": 0, "verb_disp": 0,
        }
        self.es = cma.CMAEvolutionStrategy(problem.start.astype(float).tolist(), sigma0,
                                           options)

    def propose(self) -> list[Point]:
        if self.es.stop():
            self.stopped = f"cma stopped: {dict(self.es.stop())}"
            return []
        return [Point(np.asarray(x, float), "current") for x in self.es.ask()]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        costs = []
        for x, p in zip(points, performances, strict=True):
            cost = self.problem.cost(p)
            cost = cost if np.isfinite(cost) else FAILED_COST
            if cost < self.best_cost:
                self.best_x, self.best_cost = np.asarray(x, float).copy(), cost
            costs.append(cost)
        failed = costs.count(FAILED_COST)
        if failed:
            self.notes.append(f"generation {self.es.countiter + 1}: {failed} of {len(costs)} "
                              f"trials failed; scored {FAILED_COST:g}")
        self.es.tell([np.asarray(x, float) for x in points], costs)


class _Need(Exception):
    """Raised inside the replayed solver: these points have not been measured yet."""

    def __init__(self, points: list[Point]) -> None:
        super().__init__(len(points))
        self.points = points


class FDLSLearner(BestSoFar):
    """scipy least_squares with forward differences, replayed ask/tell style."""

    name = "fdls"

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem)
        self.measured: dict[bytes, np.ndarray] = {}

    def propose(self) -> list[Point]:
        from scipy.optimize import least_squares

        if self.stopped:
            return []
        lo, hi = self.problem.bounds
        try:
            result = least_squares(self._residual, self.problem.start.astype(float),
                                   jac=self._jacobian, bounds=(lo, hi), method="trf")
        except _Need as need:
            return need.points
        self.stopped = f"least_squares ended: {result.message}"
        return []

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        for x, p in zip(points, performances, strict=True):
            x = np.asarray(x, float)
            z = self.problem.scaled_error(p)
            if not np.all(np.isfinite(z)):
                z = np.full_like(z, FAILED_RESIDUAL)
                self.notes.append(f"a trial failed; its residual counted as "
                                  f"{FAILED_RESIDUAL:g} in every index")
            self.measured[x.tobytes()] = z
            cost = float(z @ z)
            if cost < self.best_cost:
                self.best_x, self.best_cost = x.copy(), cost

    def _residual(self, x: np.ndarray) -> np.ndarray:
        z = self.measured.get(np.asarray(x, float).tobytes())
        if z is None:
            raise _Need([Point(np.array(x, float), "current")])
        return z

    def _jacobian(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, float)
        z0 = self._residual(x)
        steps = self._steps(x)
        probes = [x + h * np.eye(x.size)[j] for j, h in enumerate(steps)]
        missing = [Point(q, "probe", j) for j, q in enumerate(probes)
                   if q.tobytes() not in self.measured]
        if missing:
            raise _Need(missing)
        return np.column_stack([(self.measured[q.tobytes()] - z0) / h
                                for q, h in zip(probes, steps, strict=True)])

    def _steps(self, x: np.ndarray) -> np.ndarray:
        a = self.problem.alpha
        return np.where(x + a <= self.problem.bounds[1], a, -a)
