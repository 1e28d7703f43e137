"""The learners a scenario or sweep may name, with a line on each (built by
`brachi.learning.make_learner`). Kept here, with the files that name them, so config needs
nothing from the learning package."""

from __future__ import annotations

LEARNERS: dict[str, str] = {
    "newton": "the paper's rule: n trials a step, W = P R^-1 through the origin, dr = W^-1 e",
    "broyden": "the paper's first step, then one trial a step with Broyden's rank-1 update",
    "affine": "least-squares fit of p = W r + c over all trials (a simplex of n + 1 first)",
    "damped": "Levenberg-Marquardt on the affine model, damping adapted to the error",
    "jacobian": "the paper's first step, then one trial a step on the kept W (Broyden-updated); "
                "a fresh W when a step fails to lower the cost",
    "cma": "baseline: CMA-ES (the cma package) on the sum of squared scaled errors",
    "fdls": "baseline: scipy least_squares, forward differences of step alpha",
    "bo": "baseline: Bayesian optimisation (bayesian-optimization, brachi[bo]) of the cost "
          "over start +- max_change",
}
