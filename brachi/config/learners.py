"""The one registry of learners: each name a scenario, a sweep or the command line may give,
with a line on it, the class `brachi.learning.make_learner` builds and the optional package
it needs. Kept here, with the files that name them, so config needs nothing from the
learning package; the config's `Learner` type, the CLI's help and the factory all read it."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["LEARNERS", "LearnerEntry"]


@dataclass(frozen=True)
class LearnerEntry:
    """One learner: `summary`, a line for people; `home`, "module:Class" of the learner,
    built with the problem and `options`; `needs`, (the module it imports, how to install
    it) when that is an optional package."""

    summary: str
    home: str
    options: dict[str, object] = field(default_factory=dict)
    needs: tuple[str, str] | None = None


LEARNERS: dict[str, LearnerEntry] = {
    "newton": LearnerEntry(
        "the paper's rule: n trials a step, W = P R^-1 through the origin, dr = W^-1 e",
        "brachi.learning.newton:NewtonLearner"),
    "broyden": LearnerEntry(
        "the paper's first step, then one trial a step with Broyden's rank-1 update",
        "brachi.learning.secant:BroydenLearner"),
    "jacobian": LearnerEntry(
        "the paper's first step, then one trial a step on the kept W (Broyden-updated); a "
        "fresh W when a step fails to lower the cost", "brachi.learning.jacobian:JacobianLearner"),
    "warm": LearnerEntry(
        "the skills' prediction (`--skills`), then one trial a step on the skill's W "
        "(Broyden-updated); probing when its first trial is not caught or a step does not "
        "lower the cost", "brachi.learning.warm:WarmLearner"),
    "affine": LearnerEntry(
        "least-squares fit of p = W r + c over all trials (a simplex of n + 1 first)",
        "brachi.learning.affine:AffineLearner", {"damped": False}),
    "damped": LearnerEntry(
        "Levenberg-Marquardt on the affine model, damping adapted to the error",
        "brachi.learning.affine:AffineLearner", {"damped": True}),
    "cma": LearnerEntry(
        "baseline: CMA-ES (the cma package) on the sum of squared scaled errors",
        "brachi.learning.baselines:CMALearner"),
    "fdls": LearnerEntry(
        "baseline: scipy least_squares, forward differences of step alpha",
        "brachi.learning.baselines:FDLSLearner"),
    "bo": LearnerEntry(
        "baseline: Bayesian optimisation (bayesian-optimization, brachi[bo]) of the cost over "
        "start +- max_change", "brachi.learning.bayes:BOLearner",
        needs=("bayes_opt", "pip install 'brachi[bo]'")),
}
