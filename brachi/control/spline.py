"""Primitive desired trajectories: clamped cubic splines through a behaviour's knots.

A local behaviour's feed-forward motion is a cubic spline through its knots (Kajima et al.
2003). The spline is clamped (zero velocity at the first and last knot) so a motion starts and
stops at rest, and it holds its end values outside the knot range.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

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
        self._spline = CubicSpline(knot_t, knot_y, axis=0, bc_type="clamped", extrapolate=False)
        self._velocity = self._spline.derivative()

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
        return self._spline(np.clip(np.asarray(t, dtype=float), self._times[0], self._times[-1]))

    def derivative(self, t: ArrayLike) -> np.ndarray:
        """Spline velocity (rad/s) at times ``t`` (s); zero outside the knot range."""
        tt = np.asarray(t, dtype=float)
        inside = (tt >= self._times[0]) & (tt <= self._times[-1])
        v = self._velocity(np.clip(tt, self._times[0], self._times[-1]))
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
