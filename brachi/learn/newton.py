"""The paper's learning rule (Kajima et al. 2003, Eqs. 5-11), on plain math.

Near the current point performance is taken as linear through the origin, p = W r. One step
runs n trials: r and n - 1 neighbours, each r plus alpha on one coefficient (the first n - 1
coefficients in order: Eqs. 14-18 list five perturbed vectors for six coefficients). Then
R = [r, r', ...], P = [p, p', ...], W = P R^-1, dr = W^-1 e with e = p* - p, r <- r + dr.

The learner sees only a function from coefficients to a performance vector.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

Evaluate = Callable[[np.ndarray], np.ndarray]


class SingularStep(ValueError):
    """W could not be inverted well enough to take a step."""


@dataclass(frozen=True)
class NewtonStep:
    """One step: the trial points (columns of R), their performance (columns of P), W, dr."""

    R: np.ndarray
    P: np.ndarray
    W: np.ndarray
    dr: np.ndarray
    condition: float


def probe_points(r: np.ndarray, alpha: float) -> np.ndarray:
    """R = [r, r + alpha e_1, ..., r + alpha e_(n-1)] as columns (Eqs. 7, 14-18)."""
    n = r.size
    R = np.repeat(r[:, None], n, axis=1)
    for j in range(1, n):
        R[j - 1, j] += alpha
    return R


def newton_step(R: np.ndarray, P: np.ndarray, target: np.ndarray,
                max_condition: float = 1e8) -> NewtonStep:
    """Eqs. 9-10 from the trial matrix R and performance matrix P (columns = trials).

    The error is taken at the first column (the current point r). Raises SingularStep when R
    or W is too ill-conditioned to invert.
    """
    cond_r = np.linalg.cond(R)
    if not np.isfinite(cond_r) or cond_r > max_condition:
        raise SingularStep(f"R is ill-conditioned (cond {cond_r:.3g})")
    W = P @ np.linalg.inv(R)
    cond_w = np.linalg.cond(W)
    if not np.isfinite(cond_w) or cond_w > max_condition:
        raise SingularStep(f"W is ill-conditioned (cond {cond_w:.3g})")
    e = target - P[:, 0]
    dr = np.linalg.solve(W, e)
    return NewtonStep(R=R, P=P, W=W, dr=dr, condition=float(cond_w))


def clamp_step(dr: np.ndarray, max_change: float) -> np.ndarray:
    """Scale dr down (keeping its direction) so no component exceeds max_change."""
    peak = float(np.max(np.abs(dr))) if dr.size else 0.0
    return dr if peak <= max_change else dr * (max_change / peak)


def damped_step(R: np.ndarray, P: np.ndarray, target: np.ndarray,
                damping: float = 1e-3) -> np.ndarray:
    """A Levenberg-style step for when W is ill-conditioned: the least-squares solution of
    W dr = e damped by `damping` times W's largest singular value squared."""
    W = P @ np.linalg.pinv(R)
    e = target - P[:, 0]
    lam = damping * float(np.linalg.norm(W, 2)) ** 2
    return np.linalg.solve(W.T @ W + lam * np.eye(W.shape[1]), W.T @ e)
