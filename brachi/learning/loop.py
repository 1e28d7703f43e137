"""The ask/tell loop that drives any learner on any trial function, on plain math.

The caller's `evaluate(index, step, point)` runs one trial and says whether it succeeded. The
loop ends at the first *current* point that succeeds (the learner's own estimate: the paper's
"evaluate r(s+1)"), when the trial budget is spent, or when the learner stops. It also
records the first trial of any role that succeeded: a probe can catch by chance, and
`brachi compare` counts trials to that first success.

A step starts with each batch that holds a current point; a batch of probes alone (failed
probes run again, fdls's Jacobian) continues it. Trials are evaluated in order, one at a time,
so an optional `prefetch(jobs)` told the whole batch first may run them ahead in parallel:
what the loop keeps (and so what it records) is exactly what a serial run keeps.

`evaluate` may also say whether the trial caught and held the bar (a third value, None when
it does not say): a learner with `told_held` is then told which of a batch's trials held
(`tell(points, performances, held=...)`).

Failed trials (a performance that is not finite: the simulation diverged) are the learners'
to recover from (see each learner), with two rails here: when the batch's first point is a
current point and its trial failed, the probes after it are not run (nothing is learned
around a point being left), and after MAX_FAILURES failed trials in a row the run stops.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from brachi.learning.base import Learner, Point

Evaluate = Callable[[int, int, Point], tuple]  # (performance, success[, held or None])
Prefetch = Callable[[Sequence[tuple[int, Point]]], None]

MAX_FAILURES = 3  # failed trials in a row that end a run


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


def drive(learner: Learner, evaluate: Evaluate, budget: int,
          prefetch: Prefetch | None = None, any_role: bool = False,
          spent: Callable[[str], str] | None = None) -> Outcome:
    """Ask, evaluate and tell until success, budget (trials) or the learner stops.
    any_role: a probe that succeeds ends the run too (its point is then the estimate).
    spent: the message when the budget runs out, given "within N trials" (default: no held
    catch within them).

    The batch is told back when its points ran (all of them, or up to a failed current point
    whose probes are skipped), so a run that ends inside a batch leaves the learner one batch
    behind (it is done then). `prefetch`, when given, is called with each batch's (index,
    point) pairs within the budget before its first evaluation; some of them may then never
    be evaluated.
    """
    if budget < 1:
        raise ValueError(f"budget must be at least 1 trial, got {budget}")
    within = f"within {budget} trial{'' if budget == 1 else 's'}"
    run = _Run(learner, evaluate, budget, any_role, lambda: (spent or _no_catch)(within))
    while True:
        if run.index >= budget:
            return run.end(run.spent())
        points = learner.propose()
        if not points:
            return run.end(learner.stopped or f"{learner.name} proposed nothing more")
        if run.steps == 0 or any(p.role == "current" for p in points):
            run.steps += 1
        if prefetch is not None:
            prefetch([(run.index + k, p) for k, p in enumerate(points[:budget - run.index])])
        done = run.batch(points)
        if done is not None:
            return done


def _no_catch(within: str) -> str:
    return f"no held catch {within}"


class _Run:
    """One drive as it goes: the trials run (`index`), the steps, failed trials in a row,
    the first success and the cumulative wall time per trial."""

    def __init__(self, learner: Learner, evaluate: Evaluate, budget: int, any_role: bool,
                 spent: Callable[[], str]) -> None:
        self.learner, self.evaluate, self.budget = learner, evaluate, budget
        self.any_role, self.spent = any_role, spent
        self.t0 = time.perf_counter()
        self.index = self.steps = self.failures = 0
        self.first: int | None = None
        self.wall: list[float] = []

    def end(self, message: str) -> Outcome:
        return Outcome(False, self.steps, self.index, message, self.learner.estimate,
                       self.first, None, self.wall)

    def batch(self, points: Sequence[Point]) -> Outcome | None:
        """Evaluate the batch's points in turn and tell the learner; the Outcome when the run
        ends inside it, else None."""
        learner = self.learner
        told: list[np.ndarray] = []
        perfs: list[np.ndarray] = []
        held: list[bool] | None = [] if getattr(learner, "told_held", False) else None
        for k, point in enumerate(points):
            if self.index >= self.budget:
                return self.end(self.spent())
            p, ok, *caught = self.evaluate(self.index, self.steps, point)
            p = np.asarray(p, float)
            self.wall.append(time.perf_counter() - self.t0)
            if ok and self.first is None:
                self.first = self.index
            self.index += 1
            if ok and (point.role == "current" or self.any_role):
                return Outcome(True, self.steps, self.index, f"caught and held at step "
                               f"{self.steps}", point.x.copy(), self.first, self.index - 1,
                               self.wall)
            told.append(point.x)
            perfs.append(p)
            if held is not None:
                held = None if not caught or caught[0] is None else [*held, bool(caught[0])]
            failed = not np.all(np.isfinite(p))
            self.failures = self.failures + 1 if failed else 0
            if self.failures >= MAX_FAILURES:
                message = (f"stopped at step {self.steps}: {MAX_FAILURES} trials in a row "
                           f"failed (trials {self.index - MAX_FAILURES} to {self.index - 1}; "
                           "their `failure` says why)")
                learner.notes.append(message)
                return self.end(message)
            if failed and k == 0 and point.role == "current" and any(
                    q.role == "probe" for q in points[1:]):
                break  # no probing around a point whose trial failed
        if held is not None:
            learner.tell(told, perfs, held=held)
        else:
            learner.tell(told, perfs)
        return None
