"""The ask/tell loop that drives any learner on any trial function, on plain math.

The caller's `evaluate(index, step, point)` runs one trial and says whether it succeeded. The
loop ends at the first *current* point that succeeds (the learner's own estimate: the paper's
"evaluate r(s+1)"), when the trial budget is spent, or when the learner stops. It also
records the first trial of any role that succeeded: a probe can catch by chance, and
`brachi compare` counts trials to that first success.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from brachi.learn.base import Learner, Point

Evaluate = Callable[[int, int, Point], tuple[np.ndarray, bool]]


@dataclass
class Outcome:
    """How a drive ended. Trial indices count from 0; `wall` holds cumulative seconds."""

    success: bool
    steps: int
    n_trials: int
    message: str
    estimate: np.ndarray
    first_success: int | None = None
    success_index: int | None = None
    wall: list[float] = field(default_factory=list)


def drive(learner: Learner, evaluate: Evaluate, budget: int) -> Outcome:
    """Ask, evaluate and tell until success, budget (trials) or the learner stops.

    A step is one `propose()` batch. The batch is told back only when every point of it ran,
    so a run that ends inside a batch leaves the learner one batch behind (it is done then).
    """
    if budget < 1:
        raise ValueError(f"budget must be at least 1 trial, got {budget}")
    t0 = time.perf_counter()
    index, steps = 0, 0
    first: int | None = None
    wall: list[float] = []
    spent = f"no held catch within {budget} trials"
    while True:
        if index >= budget:
            return Outcome(False, steps, index, spent, learner.estimate, first, None, wall)
        points = learner.propose()
        if not points:
            message = learner.stopped or f"{learner.name} proposed nothing more"
            return Outcome(False, steps, index, message, learner.estimate, first, None, wall)
        steps += 1
        perfs: list[np.ndarray] = []
        for point in points:
            if index >= budget:
                return Outcome(False, steps, index, spent, learner.estimate, first, None, wall)
            p, ok = evaluate(index, steps, point)
            wall.append(time.perf_counter() - t0)
            if ok and first is None:
                first = index
            index += 1
            if ok and point.role == "current":
                return Outcome(True, steps, index, f"caught and held at step {steps}",
                               point.x.copy(), first, index - 1, wall)
            perfs.append(np.asarray(p, float))
        learner.tell([pt.x for pt in points], perfs)
