"""Learners behind one ask/tell interface (`brachi.learning.base.Learner`), and the learn loop.

`make_learner(name, problem)` builds one by name; `LEARNERS` lists the names with a line on
each. The learners see only coefficients -> performance vector (numpy only; `cma`, scipy and
the optional bayesian-optimization package for the baselines).
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Sequence

from brachi.config.learners import LEARNERS
from brachi.learning.base import Learner, Point, Problem

__all__ = ["LEARNERS", "Learner", "Point", "Problem", "LearnerUnavailable", "make_learner",
           "require_learners", "runnable_learners", "unavailable"]


class LearnerUnavailable(RuntimeError):
    """A learner whose optional package is not installed here; the message says what to
    install. Raised before any work, so nothing is written."""


def unavailable(name: str) -> str | None:
    """Why learner `name` cannot run on this machine (its optional package is missing), or
    None when it can."""
    needs = LEARNERS[name].needs if name in LEARNERS else None
    if needs is not None and importlib.util.find_spec(needs[0]) is None:
        return f"the learner {name!r} needs the {needs[0]} package: {needs[1]}"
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
    """The learner called `name` (a key of LEARNERS) for `problem`: its registry entry's
    class, imported on first use (bo's optional package only when it is asked for)."""
    if name not in LEARNERS:
        raise ValueError(f"unknown learner {name!r}; known: {', '.join(LEARNERS)}")
    entry = LEARNERS[name]
    module, cls = entry.home.split(":")
    return getattr(importlib.import_module(module), cls)(problem, **entry.options)
