"""A Bayesian-optimisation baseline: the bayesian-optimization package (`bayes_opt`, 3.x).

`bo` minimises the same cost as every learner, `Problem.cost` (the root mean square of the
scaled errors), by maximising -cost with bayes_opt's ask/tell interface
(`BayesianOptimization.suggest()` / `register()`). Honest settings, nothing tuned to the
problem:

- the box: learning.bounds intersected with start +- max_change per coefficient (the region
  the other learners' first step may reach; the whole bounds box is 9 times wider on each
  axis than the ~30 trials a run has can cover in six dimensions);
- the first trial is the start; then INITIAL_RANDOM points uniform in the box from the
  learner's own numpy Generator seeded by the problem's seed; then one `suggest()` a trial;
- bayes_opt's defaults: a Gaussian process with a Matern 5/2 kernel, upper-confidence-bound
  acquisition (kappa 2.576), its random state seeded by the problem's seed (numpy's global
  random state untouched);
- a failed trial (no finite performance) is registered as a large cost: twice the worst
  finite cost registered so far (FAILED_COST when none is), so the process learns to avoid
  the region without one enormous value flattening every other difference.

Every point is role "current": each is the learner's candidate. `estimate` is the point of
least cost measured so far. A suggestion equal to a registered point (bayes_opt refuses
duplicates) is run but not registered again (a note says so).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from brachi.learning import LearnerUnavailable
from brachi.learning.base import BestSoFar, Point, Problem

INITIAL_RANDOM = 3
FAILED_COST = 10.0  # ten tolerances (root mean square), when no finite cost is known yet
INSTALL = "pip install 'brachi[bo]'"


class BOLearner(BestSoFar):
    """Bayesian optimisation of -cost over start +- max_change within the bounds."""

    name = "bo"

    def __init__(self, problem: Problem, initial: int = INITIAL_RANDOM) -> None:
        try:
            from bayes_opt import BayesianOptimization
        except ImportError as err:
            raise LearnerUnavailable(f"the learner 'bo' needs the bayes_opt package: "
                                     f"{INSTALL}") from err
        super().__init__(problem)
        start = problem.start.astype(float)
        self.low = np.maximum(problem.bounds[0], start - problem.max_change)
        self.high = np.minimum(problem.bounds[1], start + problem.max_change)
        self.keys = [f"c{j}" for j in range(problem.n)]
        box = {k: (float(lo), float(hi))
               for k, lo, hi in zip(self.keys, self.low, self.high, strict=True)}
        self.optimizer = BayesianOptimization(None, box, random_state=problem.seed, verbose=0)
        rng = np.random.default_rng(np.random.SeedSequence([problem.seed, 0xB0]))
        self.queue = [np.clip(start, self.low, self.high),
                      *(rng.uniform(self.low, self.high) for _ in range(initial))]
        self.worst: float | None = None  # the worst finite cost registered
        self.told = 0

    def propose(self) -> list[Point]:
        if self.queue:
            return [Point(self.queue.pop(0), "current")]
        with warnings.catch_warnings():  # the GP's length-scale fit warns on small samples
            warnings.simplefilter("ignore")
            params = self.optimizer.suggest()
        x = np.clip([float(params[k]) for k in self.keys], self.low, self.high)
        return [Point(x, "current")]

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None:
        for x, p in zip(points, performances, strict=True):
            x = np.asarray(x, float)
            self.told += 1
            cost = self.problem.cost(p)
            if np.isfinite(cost):
                self.worst = cost if self.worst is None else max(self.worst, cost)
                if cost < self.best_cost:
                    self.best_x, self.best_cost = x.copy(), cost
            else:
                cost = FAILED_COST if self.worst is None else 2 * self.worst
                self.notes.append(f"trial {self.told}: the trial failed; "
                                  f"registered with cost {cost:.3g}")
            if x in self.optimizer.space:
                self.notes.append(f"trial {self.told}: bayes_opt "
                                  "suggested a point it had; not registered again")
                continue
            self.optimizer.register(x, -cost)
