"""Primitive desired trajectories: clamped cubic splines through a behaviour's knots.

A local behaviour's feed-forward motion is a cubic spline through its knots (Kajima et al.
2003). The spline is clamped (zero velocity at the first and last knot) so a motion starts and
stops at rest, and it holds its end values outside the knot range.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Primitive"]


class Primitive:
    """A clamped cubic spline through K knots of C channels.

    Args:
        times: knot times, shape (K,), s, strictly increasing, K >= 2.
        values: knot values, shape (K,) for one channel or (K, C), rad.

    Calling the primitive on a time array of shape S returns shape S + values.shape[1:]:
    the spline value (rad) inside [times[0], times[-1]], the first knot's value before it and
    the last knot's value after it. The arrays are read-only, so one instance can be shared.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike) -> None:
        knot_t = np.array(times, dtype=float)
        knot_y = np.array(values, dtype=float)
        if knot_t.ndim != 1 or knot_t.size < 2:
            raise ValueError(f"times: need a 1-D array of at least 2 knots, got {knot_t.shape}")
        if knot_y.ndim not in (1, 2) or knot_y.shape[0] != knot_t.size:
            raise ValueError(
                f"values: need shape ({knot_t.size},) or ({knot_t.size}, C), got {knot_y.shape}"
            )
        if not (np.all(np.isfinite(knot_t)) and np.all(np.isfinite(knot_y))):
            raise ValueError("times and values must be finite")
        if np.any(np.diff(knot_t) <= 0):
            raise ValueError(f"times: knot times must increase, got {knot_t.tolist()}")
        knot_t.flags.writeable = False
        knot_y.flags.writeable = False
        self._times = knot_t
        self._values = knot_y
        self._coeffs = _clamped_cubic(knot_t, knot_y)
        # d/ds of c0 s^3 + c1 s^2 + c2 s + c3, the coefficients scaled as a polynomial's are
        self._velocity_coeffs = self._coeffs[:-1] * np.array([3.0, 2.0, 1.0]).reshape(
            (3,) + (1,) * (self._coeffs.ndim - 1)
        )

    @property
    def times(self) -> np.ndarray:
        """Knot times, shape (K,), s."""
        return self._times

    @property
    def values(self) -> np.ndarray:
        """Knot values, shape (K,) or (K, C), rad."""
        return self._values

    @property
    def start(self) -> float:
        """Time of the first knot, s."""
        return float(self._times[0])

    @property
    def end(self) -> float:
        """Time of the last knot, s."""
        return float(self._times[-1])

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """Spline value (rad) at times ``t`` (s), holding the end values outside the knots."""
        # Clipping to the knot range holds the end values exactly: a spline passes its knots.
        tt = np.clip(np.asarray(t, dtype=float), self._times[0], self._times[-1])
        return _evaluate(self._coeffs, self._times, tt)

    def derivative(self, t: ArrayLike) -> np.ndarray:
        """Spline velocity (rad/s) at times ``t`` (s); zero outside the knot range."""
        tt = np.asarray(t, dtype=float)
        inside = (tt >= self._times[0]) & (tt <= self._times[-1])
        v = _evaluate(
            self._velocity_coeffs, self._times, np.clip(tt, self._times[0], self._times[-1])
        )
        return np.where(self._expand(inside), v, 0.0)

    def baseline(self, t: ArrayLike) -> np.ndarray:
        """Base line b_k(t) of Eq. 1 (rad) at times ``t`` (s).

        The straight line from the first knot (t_first, y_first) to the last knot
        (t_last, y_last), held at y_first before t_first and at y_last after t_last.
        """
        tt = np.asarray(t, dtype=float)
        t_first, t_last = self._times[0], self._times[-1]
        frac = np.clip((tt - t_first) / (t_last - t_first), 0.0, 1.0)
        y_first, y_last = self._values[0], self._values[-1]
        return y_first + self._expand(frac) * (y_last - y_first)

    def _expand(self, a: np.ndarray) -> np.ndarray:
        """Append axes to a time-shaped array so it broadcasts against the channel axis."""
        return a.reshape(a.shape + (1,) * (self._values.ndim - 1))

    def __repr__(self) -> str:
        channels = 1 if self._values.ndim == 1 else self._values.shape[1]
        return (
            f"Primitive({self._times.size} knots, {channels} channel(s), "
            f"t in [{self.start:g}, {self.end:g}] s)"
        )


# The spline's numbers are SciPy's `CubicSpline(bc_type="clamped")` and `PPoly` to the bit
# (tests/unit/test_scipy_equal.py compares them), computed here because importing
# scipy.interpolate costs half a second of every command's start.


def _clamped_cubic(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Piecewise-cubic coefficients, shape (4, K - 1) + y.shape[1:], highest power first, of
    the spline through (x, y) with zero slope at both ends."""
    dx = np.diff(x)
    dxr = dx.reshape((dx.shape[0],) + (1,) * (y.ndim - 1))
    slope = np.diff(y, axis=0) / dxr
    n = x.size
    # The knots' slopes s: a tridiagonal system, row i weighing s[i-1], s[i], s[i+1].
    diag = np.ones(n)
    diag[1:-1] = 2 * (dx[:-1] + dx[1:])
    upper = np.zeros(n - 1)
    upper[1:] = dx[:-1]
    lower = np.zeros(n - 1)
    lower[:-1] = dx[1:]
    rhs = np.zeros((n,) + y.shape[1:])
    rhs[1:-1] = 3 * (dxr[1:] * slope[:-1] + dxr[:-1] * slope[1:])
    s = _tridiagonal_solve(lower, diag, upper, rhs.reshape(n, -1)).reshape(rhs.shape)
    t = (s[:-1] + s[1:] - 2 * slope) / dxr
    return np.stack((t / dxr, (slope - s[:-1]) / dxr - t, s[:-1], y[:-1]))


def _tridiagonal_solve(
    lower: np.ndarray, diag: np.ndarray, upper: np.ndarray, rhs: np.ndarray
) -> np.ndarray:
    """x with A x = rhs (rhs (n, m)), A tridiagonal: Gaussian elimination with partial
    pivoting, LAPACK's dgtsv step for step (the solver SciPy's spline calls)."""
    dl, d, du = [float(v) for v in lower], [float(v) for v in diag], [float(v) for v in upper]
    b = np.array(rhs, dtype=float)
    n = len(d)
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):
            if d[i] == 0.0:
                raise ValueError("knot times give a singular spline system")
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            b[i + 1] = b[i + 1] - fact * b[i]
            if i < n - 2:
                dl[i] = 0.0
        else:  # rows i and i + 1 swap
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if i < n - 2:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            du[i] = temp
            row = b[i].copy()
            b[i] = b[i + 1]
            b[i + 1] = row - fact * b[i + 1]
    if d[n - 1] == 0.0:
        raise ValueError("knot times give a singular spline system")
    b[n - 1] = b[n - 1] / d[n - 1]
    if n > 1:
        b[n - 2] = (b[n - 2] - du[n - 2] * b[n - 1]) / d[n - 2]
    for i in range(n - 3, -1, -1):
        b[i] = (b[i] - du[i] * b[i + 1] - dl[i] * b[i + 2]) / d[i]
    return b


def _evaluate(coeffs: np.ndarray, x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The piecewise cubic at times t inside [x[0], x[-1]]: the piece x[i] <= t < x[i+1] (the
    last piece closed), its powers of s = t - x[i] summed from the constant up as PPoly does."""
    piece = np.clip(np.searchsorted(x, t, side="right") - 1, 0, x.size - 2)
    s = t - x[piece]
    s = s.reshape(s.shape + (1,) * (coeffs.ndim - 2))
    c = coeffs[:, piece]
    res = 0.0 + c[-1] * 1.0
    z = s
    for k in range(coeffs.shape[0] - 2, -1, -1):
        res = res + c[k] * z
        if k > 0:
            z = z * s
    return res
