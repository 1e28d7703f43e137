"""Learners behind one ask/tell interface (`brachi.learning.base.Learner`), and the learn loop.

`make_learner(name, problem)` builds one by name; `LEARNERS` lists the names with a line on
each. The learners see only coefficients -> performance vector (numpy only; `cma`, scipy and
the optional bayesian-optimization package for the baselines).
"""

from __future__ import annotations

from collections.abc import Sequence

from brachi.config.learners import LEARNERS
from brachi.learning.base import Learner, Point, Problem

__all__ = ["LEARNERS", "Learner", "Point", "Problem", "LearnerUnavailable", "make_learner",
           "require_learners", "runnable_learners", "unavailable"]


# learners that need an optional package: name -> (module to import, how to install it)
OPTIONAL: dict[str, tuple[str, str]] = {"bo": ("bayes_opt", "pip install 'brachi[bo]'")}


class LearnerUnavailable(RuntimeError):
    """A learner whose optional package is not installed here; the message says what to
    install. Raised before any work, so nothing is written."""


def unavailable(name: str) -> str | None:
    """Why learner `name` cannot run on this machine (its optional package is missing), or
    None when it can."""
    import importlib.util

    if name in OPTIONAL and importlib.util.find_spec(OPTIONAL[name][0]) is None:
        module, install = OPTIONAL[name]
        return f"the learner {name!r} needs the {module} package: {install}"
    return None


def runnable_learners() -> tuple[list[str], list[str]]:
    """Every learner that can run on this machine, and why each other one cannot."""
    names = [n for n in LEARNERS if unavailable(n) is None]
    return names, [why for n in LEARNERS if (why := unavailable(n)) is not None]


def require_learners(names: Sequence[str]) -> None:
    """Raise LearnerUnavailable for the first of `names` that cannot run on this machine."""
    for name in names:
        why = unavailable(name)
        if why is not None:
            raise LearnerUnavailable(why)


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
    if name == "jacobian":
        from brachi.learning.jacobian import JacobianLearner
        return JacobianLearner(problem)
    if name == "bo":
        from brachi.learning.bayes import BOLearner
        return BOLearner(problem)  # ImportError naming `pip install 'brachi[bo]'` without it
    if name == "cma":
        from brachi.learning.baselines import CMALearner
        return CMALearner(problem)
    if name == "fdls":
        from brachi.learning.baselines import FDLSLearner
        return FDLSLearner(problem)
    raise ValueError(f"unknown learner {name!r}; known: {', '.join(LEARNERS)}")
