"""Skills that carry: what the learned moves measured, kept and reused.

Every move brachi learns is a *skill*: the situation it started from (`Situation`: the gap
and rise it crossed, the hand, and the state the robot was in, measured as the robot
measures it), the coefficients it learned, and W, how its indices answered its coefficients
near them (an affine fit of the move's own trials closest to the learned point). A
`SkillModel` is fitted to the skills of one kind (the same coefficients learned, to the same
indices: first moves from rest, or later moves) and predicts, for a new situation, the
coefficients (a Gaussian process over the situation's features, scikit-learn's), how sure it
is (the process's standard deviation, in units of each coefficient's spread over the skills)
and the W of the nearest skill. A prediction far from every skill (`MAX_DISTANCE` in the
features' own scales) is flagged: it is no guess to take silently.

The situation's features, and their scales (what counts as "near"), are in `FEATURES`; why
these: docs/design.md, "Skills that carry".
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["FEATURES", "MAX_DISTANCE", "NEAR", "Prediction", "Situation", "Skill", "SkillModel",
           "local_jacobian"]

FEATURES: dict[str, float] = {
    "gap": 0.04,        # m along the ladder to the bar reached for
    "rise": 0.03,       # m up to it
    "cog_y": 0.05,      # m: the centre of gravity (tracker estimate) from the support bar, along y
    "cog_z": 0.05,      # m: ... and up (negative: below)
    "cog_vy": 0.15,     # m/s: its velocity (tracker)
    "cog_vz": 0.15,     # m/s
    "hip": 0.2,         # rad: the legs' hip pitch (joint encoders, both legs' mean)
    "hip_v": 1.0,       # rad/s: its velocity
}
"""Feature name -> the scale (its unit's worth of "different") that distances and the Gaussian
process's length scales are measured in."""

MAX_DISTANCE = 3.0  # scales: a situation farther than this from every skill is flagged
NEAR = 12  # the trials nearest the learned point that a skill's W is fitted to


@dataclass(frozen=True)
class Situation:
    """What a move starts from: the bar it reaches for (gap, rise: m), the hand, and the
    robot's state (`state`: FEATURES' other names -> value), all in the first move's frame
    (a right-handed move mirrored)."""

    gap: float
    rise: float
    hand: str
    state: Mapping[str, float] = field(default_factory=dict)

    def vector(self) -> np.ndarray:
        """The features in FEATURES' order, each over its scale (0 for one not measured)."""
        values = {"gap": self.gap, "rise": self.rise, **self.state}
        return np.array([float(values.get(name, 0.0)) / scale
                         for name, scale in FEATURES.items()])

    def record(self) -> dict[str, object]:
        return {"gap": self.gap, "rise": self.rise, "hand": self.hand, "state": dict(self.state)}


@dataclass(frozen=True)
class Skill:
    """One learned move: its situation, its learned coefficients (by name), and W (indices x
    coefficients, by the names in `indices` and in the coefficients' order), with where it
    was learned (`source`: a run folder and move)."""

    situation: Situation
    coefficients: Mapping[str, float]
    indices: tuple[str, ...]
    W: np.ndarray
    source: str = ""

    @property
    def kind(self) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """What a model of skills shares: the coefficients learned and the indices."""
        return tuple(self.coefficients), self.indices


@dataclass(frozen=True)
class Prediction:
    """A model's answer for a situation: coefficients (by name), their standard deviation
    (in each coefficient's own units), the W of the nearest skill, the distance to it (in
    FEATURES' scales), which skill that is, and whether the prediction is flagged (farther
    than MAX_DISTANCE from every skill)."""

    coefficients: dict[str, float]
    std: dict[str, float]
    W: np.ndarray
    distance: float
    nearest: str
    flagged: bool


class SkillModel:
    """A Gaussian process from situation features to coefficients, fitted to skills of one
    kind (`Skill.kind`)."""

    def __init__(self, skills: Sequence[Skill], seed: int = 0) -> None:
        if not skills:
            raise ValueError("a skill model needs at least one skill")
        kinds = {s.kind for s in skills}
        if len(kinds) > 1:
            raise ValueError(f"skills of {len(kinds)} kinds (coefficients and indices) cannot "
                             "share one model")
        self.skills = list(skills)
        self.names = list(self.skills[0].coefficients)
        self.X = np.array([s.situation.vector() for s in self.skills])
        self.Y = np.array([[s.coefficients[n] for n in self.names] for s in self.skills])
        self.gp = _fit(self.X, self.Y, seed)

    def predict(self, situation: Situation) -> Prediction:
        x = situation.vector()
        distances = np.linalg.norm(self.X - x, axis=1)
        k = int(np.argmin(distances))
        mean, std = self.gp.predict(x[None, :], return_std=True)
        mean, std = np.atleast_1d(mean[0]), np.atleast_1d(std[0])
        return Prediction(
            coefficients=dict(zip(self.names, (float(v) for v in mean), strict=True)),
            std=dict(zip(self.names, (float(v) for v in std), strict=True)),
            W=self.skills[k].W.copy(), distance=float(distances[k]),
            nearest=self.skills[k].source, flagged=bool(distances[k] > MAX_DISTANCE))


def _fit(X: np.ndarray, Y: np.ndarray, seed: int):
    """The Gaussian process: a constant times an anisotropic RBF over the scaled features
    (length scales from 0.3 to 30 scales), plus white noise; targets normalised. One skill:
    a constant."""
    from sklearn.gaussian_process import GaussianProcessRegressor  # 1 s of import: a run
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel  # with skills

    kernel = (ConstantKernel(1.0, (1e-2, 1e2))
              * RBF(np.ones(X.shape[1]) * 3.0, (0.3, 30.0))
              + WhiteKernel(1e-3, (1e-8, 1e-1)))
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=2,
                                  random_state=seed)
    return gp.fit(X, Y)


def local_jacobian(xs: np.ndarray, ps: np.ndarray, at: np.ndarray,
                   near: int = NEAR) -> np.ndarray | None:
    """W (indices x coefficients) of the affine fit p = W r + c over the trials nearest `at`
    (`near` of them, at least one more than the coefficients); None when too few trials or
    too little spread to fit it (rank below the coefficients)."""
    xs, ps = np.asarray(xs, float), np.asarray(ps, float)
    ok = np.all(np.isfinite(ps), axis=1)
    xs, ps = xs[ok], ps[ok]
    n = xs.shape[1] if xs.ndim == 2 else 0
    if len(xs) < n + 1:
        return None
    order = np.argsort(np.linalg.norm(xs - at, axis=1))[:max(near, n + 1)]
    A = np.column_stack([xs[order] - at, np.ones(len(order))])
    if np.linalg.matrix_rank(A[:, :n]) < n:
        return None
    theta, *_ = np.linalg.lstsq(A, ps[order], rcond=None)
    W = theta[:n].T
    return W if np.all(np.isfinite(W)) and not math.isnan(float(W.sum())) else None
