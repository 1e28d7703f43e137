"""Learners behind one ask/tell interface (`brachi.learning.base.Learner`), and the learn loop.

`make_learner(name, problem)` builds one by name; `LEARNERS` lists the names with a line on
each. The learners see only coefficients -> performance vector (numpy only; `cma` and scipy
for the baselines).
"""

from __future__ import annotations

from brachi.learning.base import Learner, Point, Problem

LEARNERS: dict[str, str] = {
    "newton": "the paper's rule: n trials a step, W = P R^-1 through the origin, dr = W^-1 e",
    "broyden": "the paper's first step, then one trial a step with Broyden's rank-1 update",
    "affine": "least-squares fit of p = W r + c over all trials (a simplex of n + 1 first)",
    "damped": "Levenberg-Marquardt on the affine model, damping adapted to the error",
    "cma": "baseline: CMA-ES (the cma package) on the sum of squared scaled errors",
    "fdls": "baseline: scipy least_squares, forward differences of step alpha",
}

__all__ = ["LEARNERS", "Learner", "Point", "Problem", "make_learner"]


def make_learner(name: str, problem: Problem) -> Learner:
    """The learner called `name` (a key of LEARNERS) for `problem`."""
    if name == "newton":
        from brachi.learning.newton import NewtonLearner
        return NewtonLearner(problem)
    if name == "broyden":
        from brachi.learning.secant import BroydenLearner
        return BroydenLearner(problem)
    if name in ("affine", "damped"):
        from brachi.learning.affine import AffineLearner
        return AffineLearner(problem, damped=name == "damped")
    if name == "cma":
        from brachi.learning.baselines import CMALearner
        return CMALearner(problem)
    if name == "fdls":
        from brachi.learning.baselines import FDLSLearner
        return FDLSLearner(problem)
    raise ValueError(f"unknown learner {name!r}; known: {', '.join(LEARNERS)}")
