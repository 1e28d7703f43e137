"""Desired joint trajectories from a behaviour tree: the paper's Eqs. 1, 2 and 4.

For a behaviour k of coordinator m, with window [t0, t1) = [t_st^m, t_st^(m+1)):

- Eq. 4: r_k = the product of the amplitude coefficients the behaviour names.
- Eq. 2: yhat_k(t) = y_k(u(t)), with u a piecewise-linear monotone time warp of the window
  that moves the primitive's onset moment (see :func:`timing_warp`).
- Eq. 1: yd(t) = r_k * (yhat_k(t) - b_k(u(t))) + b_k(u(t)), with b_k the straight base line
  from the primitive's first knot to its last.

The base line is taken at the warped time u(t), like the primitive, so the timing coefficient
moves the motion and its base line together and the amplitude coefficient always scales the
motion about the same line in primitive time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from brachi.config.models import Behaviour, BehaviourTree
from brachi.config.tree import ONSET_MARGIN, timing_range
from brachi.control.spline import Primitive

__all__ = [
    "ONSET_MARGIN",
    "SetPoints",
    "amplitude",
    "behaviour_primitive",
    "behaviour_trajectory",
    "coefficient_product",
    "desired_trajectories",
    "joint_sources",
    "moved_onset",
    "timing_range",
    "timing_warp",
]



# --------------------------------------------------------------------------- the equations


def amplitude(yhat: ArrayLike, baseline: ArrayLike, r: float) -> np.ndarray:
    """Eq. 1: ``yd = r * (yhat - b) + b`` (rad).

    Scales the motion ``yhat`` (rad) about its base line ``b`` (rad) by the dimensionless
    amplitude coefficient ``r``: r = 1 gives the primitive, r = 0 the base line, r = 2 twice
    the excursion from the base line.
    """
    yhat_a = np.asarray(yhat, dtype=float)
    b = np.asarray(baseline, dtype=float)
    return r * (yhat_a - b) + b


def moved_onset(t0: float, t1: float, onset: float, tk: float) -> tuple[float, float]:
    """Eq. 2 helper: where the timing coefficient puts the onset moment.

    Args:
        t0, t1: the coordinator's window [t_st^m, t_st^(m+1)], s (absolute).
        onset: tau, the primitive moment that moves, s (absolute).
        tk: timing coefficient, dimensionless, > 0.

    Returns:
        (tau, s) in seconds: tau clamped into the window's interior and the moved onset
        ``s = t0 + tk * (tau - t0)``, both clamped into
        [t0 + 0.02 (t1 - t0), t1 - 0.02 (t1 - t0)] so the warp stays strictly monotone.
        Clamping tau as well keeps tk = 1 the identity when the onset lies outside the window.

    Raises:
        ValueError: tk <= 0 (or not finite), or t1 <= t0.
    """
    if not np.isfinite(tk) or tk <= 0:
        raise ValueError(f"timing coefficient must be finite and > 0, got {tk!r}")
    if not t1 > t0:
        raise ValueError(f"window must have t1 > t0, got [{t0}, {t1}]")
    margin = ONSET_MARGIN * (t1 - t0)
    lo, hi = t0 + margin, t1 - margin
    tau = min(max(float(onset), lo), hi)
    s = min(max(t0 + tk * (tau - t0), lo), hi)
    return tau, s


def timing_warp(t: ArrayLike, t0: float, t1: float, onset: float, tk: float) -> np.ndarray:
    """Eq. 2 (our reading): the warped time u(t), s, with yhat_k(t) = y_k(u(t)).

    A piecewise-linear monotone map of the coordinator window [t0, t1] onto itself that sends
    ``t0 -> t0``, ``s -> tau`` and ``t1 -> t1``, linear in between and the identity outside the
    window, where tau is the onset (s, absolute) and ``s = t0 + tk * (tau - t0)`` its moved
    time (both clamped, see :func:`moved_onset`). So tk = 1 reproduces the primitive exactly;
    tk > 1 makes the onset moment happen later (tk * (tau - t0) after the coordinator start),
    tk < 1 earlier; the window ends stay put and y_k(u(t)) stays continuous in value.

    Args:
        t: times, s (any shape).
        t0, t1: the window [t_st^m, t_st^(m+1)], s.
        onset: tau, s (absolute).
        tk: timing coefficient, dimensionless, > 0.

    Raises:
        ValueError: tk <= 0.
    """
    tau, s = moved_onset(t0, t1, onset, tk)
    tt = np.asarray(t, dtype=float)
    warped = np.interp(tt, [t0, s, t1], [t0, tau, t1])
    return np.where((tt >= t0) & (tt <= t1), warped, tt)


def coefficient_product(names: Sequence[str], coefficients: Mapping[str, float]) -> float:
    """Eq. 4: r_k = prod_i r_i over the named coefficients (dimensionless).

    A name missing from ``coefficients`` counts as 1.0; an empty list gives 1.0.
    """
    r = 1.0
    for name in names:
        r *= float(coefficients.get(name, 1.0))
    return r


# --------------------------------------------------------------------------- one behaviour


@lru_cache(maxsize=512)
def _cached_primitive(times: tuple[float, ...], values: tuple[tuple[float, ...], ...]) -> Primitive:
    # Keyed on the knot numbers themselves, so a cached spline depends only on its inputs.
    return Primitive(times, values)


def _channels(tree: BehaviourTree, behaviour: Behaviour) -> list[str]:
    return list(tree.joint_groups[behaviour.group])


def behaviour_primitive(behaviour: Behaviour, channels: Sequence[str]) -> Primitive:
    """The behaviour's primitive y_k: a clamped spline, times in s from the coordinator start.

    Column c of the primitive's values is channel ``channels[c]`` (rad).
    """
    times = tuple(float(k.t) for k in behaviour.knots)
    values = tuple(tuple(k.angles[c] for c in channels) for k in behaviour.knots)
    return _cached_primitive(times, values)


def behaviour_trajectory(
    behaviour: Behaviour,
    channels: Sequence[str],
    window: tuple[float, float],
    coefficients: Mapping[str, float],
    times: ArrayLike,
) -> np.ndarray:
    """Desired angles (rad) of one behaviour, shape (N, C), at absolute times (s), shape (N,).

    Applies Eq. 4 (r_k from ``behaviour.amplitude``), Eq. 2 (warp with ``behaviour.timing``,
    onset ``window[0] + behaviour.onset_time``) and then Eq. 1, with primitive and base line
    both read at the warped time. Missing coefficient names count as 1.0. Times outside the
    window are evaluated as they are (the warp is the identity there); the caller picks the
    times the behaviour is active.
    """
    return _trajectory(behaviour, behaviour_primitive(behaviour, channels), window,
                       coefficients, np.asarray(times, dtype=float))


def _trajectory(behaviour: Behaviour, prim: Primitive, window: tuple[float, float],
                coefficients: Mapping[str, float], tt: np.ndarray) -> np.ndarray:
    """`behaviour_trajectory` with its primitive given."""
    t0, t1 = window
    if behaviour.timing is None:
        u = tt
    else:
        tk = float(coefficients.get(behaviour.timing, 1.0))
        u = timing_warp(tt, t0, t1, t0 + behaviour.onset_time, tk)
    s = u - t0  # primitive time: knot times are relative to the coordinator start
    r = coefficient_product(behaviour.amplitude, coefficients)
    return amplitude(prim(s), prim.baseline(s), r)


# --------------------------------------------------------------------------- the tree


def joint_sources(tree: BehaviourTree, joints: Sequence[str]) -> dict[str, list[tuple[str, str]]]:
    """Joint -> [(coordinator, behaviour), ...] that drive it, in time order.

    Every joint of ``joints`` appears; a joint nothing drives maps to an empty list.
    """
    sources: dict[str, list[tuple[str, str]]] = {j: [] for j in joints}
    for cname, coord in tree.coordinators.items():
        for bname, beh in coord.behaviours.items():
            for members in tree.joint_groups[beh.group].values():
                for joint in members:
                    if joint in sources and (cname, bname) not in sources[joint]:
                        sources[joint].append((cname, bname))
    return sources


def _coordinator_drivers(tree: BehaviourTree, cname: str) -> dict[str, tuple[str, str]]:
    """Joint -> (behaviour, channel) for one coordinator; a joint driven twice is an error."""
    drivers: dict[str, tuple[str, str]] = {}
    for bname, beh in tree.coordinators[cname].behaviours.items():
        for channel, members in tree.joint_groups[beh.group].items():
            for joint in members:
                if joint in drivers:
                    other = drivers[joint]
                    raise ValueError(
                        f"coordinators.{cname}: joint {joint!r} is driven by both "
                        f"{other[0]}.{other[1]} and {bname}.{channel}"
                    )
                drivers[joint] = (bname, channel)
    return drivers


def desired_trajectories(
    tree: BehaviourTree,
    joints: Sequence[str],
    coefficients: Mapping[str, float],
    times: ArrayLike,
) -> np.ndarray:
    """Desired joint angles (rad), shape (len(times), len(joints)), columns in ``joints`` order.

    Args:
        tree: the behaviour file.
        joints: joint names, in actuator order; names nothing drives are allowed.
        coefficients: coefficient name -> value (dimensionless); missing names count as 1.0.
        times: trial times, s, shape (N,), any order.

    Rules:
        - In coordinator m's window [t_st^m, t_st^(m+1)) its behaviours drive their group's
          joints: each channel's value goes to every joint listed for that channel, through
          Eqs. 4, 2 and 1 (:func:`behaviour_trajectory`).
        - For t >= ``tree.end`` the last coordinator's behaviours hold their values at
          ``tree.end``.
        - A joint the active coordinator does not drive holds the value it had when an earlier
          coordinator last drove it (that coordinator's value at its window end), else its
          ``tree.posture`` value (0.0 if absent). Before the first coordinator starts every
          joint holds its posture.

    Raises:
        ValueError: times not 1-D or not finite, a joint listed twice, a joint driven by two
            behaviours of one coordinator, or a timing coefficient <= 0.
    """
    return SetPoints(tree, joints, times)(coefficients)


class SetPoints:
    """`desired_trajectories` of one tree, joint list and times as a function of the
    coefficients: what they do not change (which rows each coordinator drives, the
    primitives, the columns) is worked out once, here; each call computes the rest, the same
    numbers `desired_trajectories` gives. Raises as it does, here."""

    def __init__(self, tree: BehaviourTree, joints: Sequence[str], times: ArrayLike) -> None:
        tt = _checked_times(times)
        column = {j: i for i, j in enumerate(joints)}
        if len(column) != len(joints):
            raise ValueError("joints: a joint is listed more than once")
        self.shape = (tt.size, len(joints))
        self.posture = np.array([float(tree.posture.get(j, 0.0)) for j in joints])
        windows = tree.windows()
        names = list(tree.coordinators)
        starts = np.array([windows[n][0] for n in names])
        active = np.searchsorted(starts, tt, side="right") - 1  # -1: before the first start
        # per coordinator: its rows, and per behaviour what it needs and where its values go
        self.plan: list[tuple[np.ndarray | slice, list[tuple]]] = []
        for m, cname in enumerate(names):
            window = windows[cname]
            rows = _rows(np.flatnonzero(active == m))
            _coordinator_drivers(tree, cname)  # a joint driven twice in one window is an error
            # the last coordinator's behaviours hold their values at its end
            t_eval = np.minimum(tt[rows], window[1]) if m == len(names) - 1 else tt[rows]
            # the window's times and its end together: the end value is what the driven
            # joints hold once a later coordinator stops driving them
            at = np.append(t_eval, window[1])
            behaviours = []
            for beh in tree.coordinators[cname].behaviours.values():
                channels = _channels(tree, beh)
                cols = [(c, column[j]) for c, ch in enumerate(channels)
                        for j in tree.joint_groups[beh.group][ch] if j in column]
                src, dst = [c for c, _ in cols], [j for _, j in cols]
                into = (rows, dst) if isinstance(rows, slice) else np.ix_(rows, dst)
                behaviours.append((beh, behaviour_primitive(beh, channels), window, at, src,
                                   dst, into))
            self.plan.append((rows, behaviours))

    def __call__(self, coefficients: Mapping[str, float]) -> np.ndarray:
        """Desired joint angles (rad), shape (len(times), len(joints))."""
        held = self.posture.copy()
        out = np.empty(self.shape)
        out[:] = held
        for rows, behaviours in self.plan:
            out[rows] = held
            for beh, prim, window, at, src, dst, into in behaviours:
                values = _trajectory(beh, prim, window, coefficients, at)
                out[into] = values[:-1, src]
                held[dst] = values[-1, src]
        return out


def _rows(rows: np.ndarray) -> np.ndarray | slice:
    """Row indices as a slice when they are one ascending run (a view when indexing)."""
    if rows.size and rows[-1] - rows[0] == rows.size - 1:
        return slice(int(rows[0]), int(rows[-1]) + 1)
    return rows


def _checked_times(times: ArrayLike) -> np.ndarray:
    tt = np.asarray(times, dtype=float)
    if tt.ndim != 1:
        raise ValueError(f"times: need a 1-D array, got shape {tt.shape}")
    if not np.all(np.isfinite(tt)):
        raise ValueError("times: must be finite")
    return tt
