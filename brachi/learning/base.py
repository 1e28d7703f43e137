"""What every learner shares: the problem it is given, the points it asks for, its interface.

A learner sees only a function from coefficients to a performance vector, through an
ask/tell loop: `propose()` returns the points to evaluate next, `tell()` hands back their
performance vectors. It never sees the simulator, the catch or the success rule: the loop
(`brachi.learning.loop.drive`) decides when to stop. numpy only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, Protocol, runtime_checkable

import numpy as np

Role = Literal["current", "probe"]


@dataclass(frozen=True)
class Problem:
    """What a learner is told.

    start: initial coefficients (dimensionless); target: p*, one value per index (m or rad);
    tolerance: per index, the error scale (m or rad) that makes the indices comparable;
    alpha: probe perturbation; bounds: every coefficient stays in [low, high] (numbers, or
    arrays of one bound per coefficient); max_change:
    largest change of a coefficient in one step; seed: for learners that draw random numbers;
    names: the coefficients' names, for notes (optional); jacobian: W (indices x
    coefficients) measured before, on a problem like this one, for learners that keep one
    (optional; the others ignore it).
    """

    start: np.ndarray
    target: np.ndarray
    tolerance: np.ndarray
    alpha: float = 0.05
    bounds: tuple[float | np.ndarray, float | np.ndarray] = (0.25, 2.5)
    max_change: float = 0.5
    seed: int = 0
    names: tuple[str, ...] = ()
    jacobian: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of coefficients."""
        return int(self.start.size)

    def name(self, j: int) -> str:
        """Coefficient j's name ("coefficient j+1" when the problem has no names)."""
        return self.names[j] if j < len(self.names) else f"coefficient {j + 1}"

    def scaled_error(self, p: np.ndarray) -> np.ndarray:
        """(p - p*) / tolerance: the residual in units of each index's tolerance."""
        return (np.asarray(p, float) - self.target) / self.tolerance

    def cost(self, p: np.ndarray) -> float:
        """sqrt(mean of squared scaled errors): at most 1 when every index is within its
        tolerance; inf when p is not finite."""
        z = self.scaled_error(p)
        return float(np.sqrt(z @ z / z.size)) if np.all(np.isfinite(z)) else float("inf")

    def clip(self, r: np.ndarray) -> np.ndarray:
        """r inside the bounds."""
        return np.clip(r, *self.bounds)


@dataclass(frozen=True)
class Point:
    """A point a learner asks to evaluate.

    role "current": the learner's estimate of the answer (a held catch here ends `brachi
    learn`); "probe": a measurement near it. `coefficient`: the index of the coefficient a
    probe perturbs, when it perturbs one.
    """

    x: np.ndarray
    role: Role = "current"
    coefficient: int | None = None


@runtime_checkable
class Learner(Protocol):
    """The interface of every learner (ask/tell).

    `propose()` returns the next points to evaluate, an empty list when the learner has
    nothing more to try (`stopped` then says why). `tell(points, performances)` gives back
    the performance vector of every proposed point, in order (non-finite when a trial
    failed), except that when the first point is a current point whose trial failed the
    loop runs no probe after it: `tell` then gets that point alone. `estimate` is the
    learner's current answer. `notes` has one line for every safety rail that acted and
    every recovery made: each is a rail event (a run's `rail_events` counts them).
    """

    name: str
    notes: list[str]
    stopped: str | None

    def propose(self) -> list[Point]: ...

    def tell(self, points: Sequence[np.ndarray], performances: Sequence[np.ndarray]) -> None: ...

    @property
    def estimate(self) -> np.ndarray: ...


def step_within(r: np.ndarray, dr: np.ndarray, problem: Problem) -> tuple[np.ndarray, list[str]]:
    """r + dr with the two safety rails, and a line for each rail that acted: dr scaled down
    so no coefficient moves more than max_change (direction kept), then the result clipped
    to the bounds."""
    acted = []
    peak = float(np.max(np.abs(dr))) if dr.size else 0.0
    if peak > problem.max_change:
        scale = problem.max_change / peak
        dr = dr * scale
        acted.append(f"the step was scaled to {scale:.3g} of its length so no coefficient "
                     f"moves more than max_change {problem.max_change:g}")
    x = r + dr
    clipped = problem.clip(x)
    for j in np.flatnonzero(clipped != x):
        acted.append(f"{problem.name(int(j))} {x[j]:.3g} kept at the bound {clipped[j]:g}")
    return clipped, acted


class BestSoFar:
    """What the learners that answer with the best point measured share: that point
    (`estimate`, the start until a trial is told), its cost, their notes and stop reason."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.best_x = problem.start.astype(float).copy()
        self.best_cost = float("inf")
        self.notes: list[str] = []
        self.stopped: str | None = None

    @property
    def estimate(self) -> np.ndarray:
        return self.best_x.copy()


def solve_step(W: np.ndarray, e: np.ndarray) -> np.ndarray:
    """dr with W dr = e: W^-1 e (the paper's) when W is square; with fewer or more indices
    than coefficients, the least-squares (and least-norm) step W^+ e, which is the same there."""
    if W.shape[0] == W.shape[1]:
        return np.linalg.solve(W, e)
    return np.linalg.lstsq(W, e, rcond=None)[0]
