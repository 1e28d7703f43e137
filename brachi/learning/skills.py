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
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.config.tree import timing_range
from brachi.engine.situation import FEATURES, Situation

__all__ = ["FEATURES", "MAX_DISTANCE", "NEAR", "Prediction", "Situation", "Skill", "SkillBook",
           "SkillModel", "local_jacobian", "prediction_record", "skill_from_record", "skill_of",
           "skill_record", "skills_of", "within_bounds"]

MAX_DISTANCE = 3.0  # scales: a situation farther than this from every skill is flagged
NEAR = 12  # the trials nearest the learned point that a skill's W is fitted to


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
    kind: str = "later"  # "first": a move from rest; "later": a move after a catch

    @property
    def kind_key(self) -> tuple[str, tuple[str, ...], tuple[str, ...]]:
        """What a model of skills shares: the kind, the coefficients learned, the indices."""
        return self.kind, tuple(self.coefficients), self.indices


@dataclass(frozen=True)
class Prediction:
    """A model's answer for a situation: coefficients (by name), their standard deviation
    (in each coefficient's own units), the W of the nearest skill, the distance to it (in
    FEATURES' scales), which skill that is, and whether the prediction is flagged (farther
    than MAX_DISTANCE from every skill)."""

    coefficients: dict[str, float]
    std: dict[str, float]
    W: np.ndarray | None  # None when no skill of the kind measured one
    distance: float
    nearest: str
    flagged: bool


class SkillModel:
    """A Gaussian process from situation features to coefficients, fitted to skills of one
    kind (`Skill.kind`)."""

    def __init__(self, skills: Sequence[Skill], seed: int = 0) -> None:
        if not skills:
            raise ValueError("a skill model needs at least one skill")
        kinds = {s.kind_key for s in skills}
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
        measured = [j for j, s in enumerate(self.skills) if np.all(np.isfinite(s.W))]
        w = min(measured, key=lambda j: distances[j]) if measured else k
        mean, std = self.gp.predict(x[None, :], return_std=True)
        mean, std = np.atleast_1d(mean[0]), np.atleast_1d(std[0])
        return Prediction(
            coefficients=dict(zip(self.names, (float(v) for v in mean), strict=True)),
            std=dict(zip(self.names, (float(v) for v in std), strict=True)),
            W=self.skills[w].W.copy() if measured else None, distance=float(distances[k]),
            nearest=self.skills[k].source, flagged=bool(distances[k] > MAX_DISTANCE))


def _fit(X: np.ndarray, Y: np.ndarray, seed: int):
    """The Gaussian process: a constant times an anisotropic RBF over the scaled features
    (length scales from 0.3 to 30 scales), plus white noise; targets normalised. One skill:
    a constant."""
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor  # 1 s of import: a run
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel  # with skills

    kernel = (ConstantKernel(1.0, (1e-2, 1e2))
              * RBF(np.ones(X.shape[1]) * 3.0, (0.3, 30.0))
              + WhiteKernel(1e-3, (1e-8, 1e-1)))
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=2,
                                  random_state=seed)
    with warnings.catch_warnings():  # a bound reached is a fit, not a failure, with few skills
        warnings.simplefilter("ignore", ConvergenceWarning)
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


def skills_of(result: Mapping, first: tuple[list[str], list[str]],
              later: tuple[list[str], list[str]] | None, source: str = "") -> list[Skill]:
    """The skills a run's result.json (`result`) gives: its first move when it was learned,
    and each later move learned (caught, held, every index within its tolerance). `first`
    and `later`: (the coefficients learned, the indices) of the first and later moves; W of
    each is fitted to its own trials (`local_jacobian`) and a move without enough of them
    (a catch at its first trial) takes the nearest skill's of its kind instead. Each skill's
    source is "move K", after `source` and ": " when given (skills.json names the move
    alone: the folder's files do not say where it is)."""
    prefix = f"{source}: " if source else ""
    out = []
    if result["success"] and result.get("situation"):  # none: a run that kept no situation
        out.append(_skill("first", result["situation"], result["coefficients"],
                          result["trials"], *first, f"{prefix}move 0",
                          result.get("prediction")))
    for move in result.get("moves") or () if later is not None else ():
        if move["success"] and move["within_tolerance"] and move.get("situation"):
            out.append(_skill("later", move["situation"], move["coefficients"],
                              move["trials"], *later, f"{prefix}move {move['move']}",
                              move.get("prediction")))
    return _fill_jacobians(out)


def _skill(kind: str, situation: Mapping, coefficients: Mapping, trials: Sequence[Mapping],
           names: list[str], indices: list[str], source: str,
           prediction: Mapping | None = None) -> Skill:
    """A skill from a learned move's trials; W fitted to them, or (too few: a catch at a
    prediction's first trial) the W that prediction carried."""
    learned = {n: float(coefficients[n]) for n in names}
    xs = np.array([[t["coefficients"][n] for n in names] for t in trials], float)
    ps = np.array([[np.nan if t["performance"][i] is None else t["performance"][i]
                    for i in indices] for t in trials], float)
    W = local_jacobian(xs, ps, np.array(list(learned.values())))
    if W is None and prediction is not None and prediction.get("W"):
        W = np.array(prediction["W"], float)
    return Skill(Situation(situation["gap"], situation["rise"], situation["hand"],
                           dict(situation["state"])), learned, tuple(indices),
                 np.full((len(indices), len(names)), np.nan) if W is None else W, source,
                 kind)


def _fill_jacobians(skills: list[Skill]) -> list[Skill]:
    """Each skill whose own trials gave no W takes the nearest skill's of its kind that
    has one (left without one when none has)."""
    out = []
    for skill in skills:
        if np.all(np.isfinite(skill.W)):
            out.append(skill)
            continue
        known = [s for s in skills if s.kind_key == skill.kind_key and np.all(np.isfinite(s.W))]
        if known:
            x = skill.situation.vector()
            near = min(known, key=lambda s: float(np.linalg.norm(s.situation.vector() - x)))
            skill = Skill(skill.situation, skill.coefficients, skill.indices, near.W.copy(),
                          skill.source, skill.kind)
        out.append(skill)
    return out


def skill_record(skill: Skill) -> dict:
    """A skill as skills.json holds it (`brachi.runs.records.SkillRecord`; W null when none
    was measured)."""
    measured = bool(np.all(np.isfinite(skill.W)))
    return {"kind": skill.kind, "situation": skill.situation.record(),
            "coefficients": dict(skill.coefficients), "indices": list(skill.indices),
            "W": [[float(v) for v in row] for row in skill.W] if measured else None,
            "source": skill.source}


def skill_from_record(record: Mapping, folder: str = "") -> Skill:
    """A skill of skills.json, read back (already checked against its record); `folder`:
    the run folder it was read from, its source's prefix (skills.json names the move)."""
    s = record["situation"]
    shape = (len(record["indices"]), len(record["coefficients"]))
    W = np.full(shape, np.nan) if record["W"] is None else np.array(record["W"], float)
    return Skill(Situation(s["gap"], s["rise"], s["hand"], dict(s["state"])),
                 dict(record["coefficients"]), tuple(record["indices"]), W,
                 f"{folder}: {record['source']}" if folder else record["source"], record["kind"])


class SkillBook:
    """Skills of every kind: a model for each kind (`Skill.kind_key`), fitted on first use
    and again after a skill of its kind is added (the moves learned so far in a run)."""

    def __init__(self, skills: Sequence[Skill] = (), seed: int = 0) -> None:
        self.skills, self.seed = list(skills), seed
        self._models: dict[tuple, SkillModel] = {}

    def add(self, skill: Skill) -> None:
        """One skill more (a W its trials could not give taken from the nearest of its
        kind)."""
        self.skills = _fill_jacobians([*self.skills, skill])
        self._models.pop(skill.kind_key, None)

    def predict(self, kind: str, names: Sequence[str], indices: Sequence[str],
                situation: Situation) -> Prediction | None:
        """The prediction of the model of this kind (a move from rest or after a catch, these
        coefficients learned, these indices), or None when no skill is of that kind."""
        key = (kind, tuple(names), tuple(indices))
        if key not in self._models:
            mine = [s for s in self.skills if s.kind_key == key]
            if not mine:
                return None
            self._models[key] = SkillModel(mine, self.seed)
        return self._models[key].predict(situation)


def skill_of(record: Mapping, kind: str, names: Sequence[str], indices: Sequence[str],
             source: str) -> Skill:
    """The skill of one learned move's record (result.json's, or a later move's): its
    situation, its learned coefficients `names`, W from its trials on `indices`."""
    return _skill(kind, record["situation"], record["coefficients"], record["trials"],
                  list(names), list(indices), source, record.get("prediction"))


def prediction_record(prediction: Prediction) -> dict:
    """A prediction as a record keeps it: the coefficients predicted and their standard
    deviations, the nearest skill and the distance to it (FEATURES' scales), flagged."""
    return {"coefficients": dict(prediction.coefficients), "std": dict(prediction.std),
            "nearest": prediction.nearest, "distance": prediction.distance,
            "flagged": prediction.flagged,
            "W": None if prediction.W is None else [[float(v) for v in row]
                                                    for row in prediction.W]}


def within_bounds(prediction: Prediction, scenario: Scenario,
                  tree: BehaviourTree) -> Prediction:
    """The prediction with each coefficient kept inside `learning.bounds` (and a timing
    coefficient where Eq. 2 moves its onset), where a learner may start."""
    low, high = scenario.learning.bounds
    inside = {}
    for name, value in prediction.coefficients.items():
        lo, hi = timing_range(tree, name)
        inside[name] = min(max(value, low, lo), high, hi)
    return replace(prediction, coefficients=inside)
