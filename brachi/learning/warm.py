"""A warm start from the skills: the predicted coefficients, then Newton steps on the W the
skill model carries, probing only when the prediction turns out wrong.

`WarmLearner` is `brachi.learning.jacobian.JacobianLearner` started from the prediction with
the skill's W (`Problem.start`, `Problem.jacobian`): the first trial is the prediction
alone; a step is one trial on the kept W (Broyden-updated); a step that does not lower the
cost measures a fresh W around the best point (the paper's batch). One thing more: when the
prediction's first trial is not even caught, the skill does not hold here, and the learner
probes around it at once (a note), not stepping on a W from elsewhere.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brachi.learning.base import Problem
from brachi.learning.jacobian import JacobianLearner
from brachi.learning.newton import ProbeBatch

__all__ = ["WarmLearner"]


class WarmLearner(JacobianLearner):
    """The skills' prediction, then the kept W; probing when its first trial is not caught
    or a step does not lower the cost."""

    name = "warm"
    told_held = True  # the loop says which trials caught and held

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem)
        self.first = problem.jacobian is not None  # the prediction's trial comes first

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray],
             held: Sequence[bool] | None = None) -> None:
        first, self.first = self.first, False
        super().tell(points, performances)
        if first and held is not None and not held[0] and not self.stopped:
            self.fallbacks += 1
            self.notes.append(f"step {self.steps}: the prediction's trial did not catch and "
                              "hold; fallback: probing around it for a W of this move's own")
            self.steps += 1
            self.batch = ProbeBatch(self.best_x, self.problem, self.steps)
