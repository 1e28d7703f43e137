"""Performance indices p(s) computed from a tracker `Track` (Kajima et al. 2003, Eq. 12).

Each index is an `IndexSpec` from a small vocabulary:

- ``min_distance``: min of |P - Q|, using only the components named by `axes`, over the track
  samples with window[0] <= t <= window[1] and the track at window[1] itself (interpolated
  between the samples around it: a catch ends the window between two samples);
- ``angle``: at the grasp moment (the track interpolated between the samples around it), the
  signed angle in the plane `axes` from `reference` to the axis from point of[0] to of[1];
- ``deviation``: at the grasp moment, (P - Q) along the one axis;
- ``speed``: at the grasp moment, |dP/dt| (m/s) of the components named by `axes`: the
  central difference of the track one tracker sample either side (the bars stand still, so
  this is the speed relative to the bar; a jaw closes only below `grip.max_speed`);
- ``normal_angle``: at the grasp moment, the angle (0 to pi/2 rad) between the line
  `reference` and the normal of the plane through the three markers of[0], of[1], of[2]
  (either sense of each: a line angle, the same for the motion's left/right mirror image).
  With of = [shoulder, elbow, hand] the normal is the elbow's hinge axis, which the hand (no
  wrist) turns with: with reference (1, 0, 0), how far the grip axis is turned from the bar's.

Reading the track between samples keeps every index a continuous function of the motion: a
trial whose catch moves by a few ms does not jump by a sample.

P is the track point named by `of` (a marker, ``cog`` or ``com``). Q is `to`:

- ``target_point``: the given (x, y, z) point;
- ``target_bar``: the bar's axis, a line along x through (y, z) = target_bar. A line along x
  has no x of its own, so where `axes` includes x the target point's x stands in for it.

Angle sign: with `axes` = "uw" (e.g. "yz"), both vectors are projected onto the (u, w) plane
and angle = atan2(ref_u * v_w - ref_w * v_u, ref_u * v_u + ref_w * v_w), in (-pi, pi]. It is
positive when the reference turns toward the axis in the sense from +u toward +w: a
right-handed turn about u x w (yz: about +x, counterclockwise when seen from +x looking back
at the origin; xy: about +z; xz: about -y). Example: of = [pelvis, neck], reference (0, 0, 1),
axes "yz": a body leaning toward +y (the moving direction) has a negative angle.

Units: m and rad; times in s. numpy only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from brachi.config.models import IndexSpec
from brachi.measure.tracking import Track

__all__ = ["cost", "errors", "evaluate", "grasp_moment", "signed_angle", "within_tolerance"]

_AXIS = {"x": 0, "y": 1, "z": 2}


def _components(axes: str) -> list[int]:
    return [_AXIS[a] for a in axes]


def _target(
    to: str, target_bar: tuple[float, float], target_point: tuple[float, float, float]
) -> np.ndarray:
    """Q as a 3-vector (m): for the bar, (target point x, bar y, bar z)."""
    if to == "target_point":
        return np.asarray(target_point, dtype=float)
    if to == "target_bar":
        return np.array([target_point[0], target_bar[0], target_bar[1]], dtype=float)
    raise ValueError(f"to: unknown target {to!r}")


def _window_mask(track: Track, window: tuple[float, float]) -> np.ndarray:
    lo, hi = window
    mask = (track.time >= lo) & (track.time <= hi)
    if not mask.any():
        raise ValueError(
            f"window [{lo}, {hi}] s holds no track sample (track spans "
            f"{track.time[0] if track.time.size else 'nothing'} to "
            f"{track.time[-1] if track.time.size else 'nothing'} s)"
        )
    return mask


def signed_angle(reference: np.ndarray, axis: np.ndarray, axes: str) -> float:
    """Signed angle (rad) in the plane `axes` from `reference` to `axis` (both 3-vectors).

    Positive from the plane's first axis toward its second (see the module docstring).
    Raises ValueError if either vector has no component in the plane.
    """
    if len(axes) != 2:
        raise ValueError(f"axes: an angle is measured in a plane, got {axes!r}")
    u, w = _components(axes)
    r = np.asarray(reference, dtype=float)
    v = np.asarray(axis, dtype=float)
    if math.hypot(r[u], r[w]) == 0:
        raise ValueError(f"reference {r.tolist()} has no component in the {axes} plane")
    if math.hypot(v[u], v[w]) == 0:
        raise ValueError(f"axis {v.tolist()} has no component in the {axes} plane")
    cross = r[u] * v[w] - r[w] * v[u]
    dot = r[u] * v[u] + r[w] * v[w]
    return float(math.atan2(cross, dot))


def _index(
    spec: IndexSpec,
    track: Track,
    window: tuple[float, float],
    grasp_time: float,
    target_bar: tuple[float, float],
    target_point: tuple[float, float, float],
) -> float:
    comps = _components(spec.axes)
    if spec.kind == "min_distance":
        mask = _window_mask(track, window)
        q = _target(spec.to, target_bar, target_point)
        path = np.vstack([track.point(spec.of)[mask], track.at(spec.of, window[1])])
        return float(np.min(np.linalg.norm(path[:, comps] - q[comps], axis=1)))
    if spec.kind == "angle":
        a, b = spec.of
        axis = track.at(b, grasp_time) - track.at(a, grasp_time)
        return signed_angle(np.asarray(spec.reference), axis, spec.axes)
    if spec.kind == "deviation":
        q = _target(spec.to, target_bar, target_point)
        return float(track.at(spec.of, grasp_time)[comps[0]] - q[comps[0]])
    if spec.kind == "normal_angle":
        a, b, c = (track.at(name, grasp_time) for name in spec.of)
        normal = np.cross(b - a, c - b)
        ref = np.asarray(spec.reference, dtype=float)
        size = float(np.linalg.norm(normal)) * float(np.linalg.norm(ref))
        if size == 0:  # the three markers on a line: no plane
            return math.nan
        return float(math.acos(min(1.0, abs(float(normal @ ref)) / size)))
    if spec.kind == "speed":
        h = float(np.median(np.diff(track.time))) if track.time.size > 1 else 1.0
        ahead, behind = track.at(spec.of, grasp_time + h), track.at(spec.of, grasp_time - h)
        return float(np.linalg.norm((ahead - behind)[comps]) / (2 * h))
    raise ValueError(f"kind: unknown index kind {spec.kind!r}")


def evaluate(
    specs: Mapping[str, IndexSpec],
    track: Track,
    window: tuple[float, float],
    grasp_time: float,
    target_bar: tuple[float, float],
    target_point: tuple[float, float, float],
) -> dict[str, float]:
    """The performance vector p(s): index name -> value (m or rad), in spec order.

    window: (start, end) s, inclusive, the approach window of the min_distance indices;
    grasp_time: s, the catch moment (or `grasp_moment` when nothing was caught) for angle and
    deviation indices; target_bar: (y, z) m of the target bar's axis; target_point:
    (x, y, z) m.
    """
    return {
        name: _index(spec, track, window, grasp_time, target_bar, target_point)
        for name, spec in specs.items()
    }


def errors(specs: Mapping[str, IndexSpec], perf: Mapping[str, float]) -> dict[str, float]:
    """e = p* - p per index (m or rad), in spec order."""
    return {name: float(spec.target - perf[name]) for name, spec in specs.items()}


def within_tolerance(specs: Mapping[str, IndexSpec], perf: Mapping[str, float]) -> dict[str, bool]:
    """Index name -> |p* - p| <= tolerance, in spec order (a non-finite p is never within)."""
    return {
        name: bool(math.isfinite(perf[name]) and abs(spec.target - perf[name]) <= spec.tolerance)
        for name, spec in specs.items()
    }


def cost(specs: Mapping[str, IndexSpec], perf: Mapping[str, float]) -> float:
    """sqrt(mean over indices of ((p* - p) / tolerance)^2): 1 when every index is one
    tolerance off, at most 1 when all are within; inf when an index is not finite."""
    z = [(spec.target - perf[name]) / spec.tolerance for name, spec in specs.items()]
    if not all(math.isfinite(v) for v in z):
        return float("inf")
    return math.sqrt(sum(v * v for v in z) / len(z))


GRASP_FIT = 4
"""Samples either side of the nearest one that the grasp moment's parabola is fitted to."""


def grasp_moment(
    track: Track, hand: str, window: tuple[float, float], target_bar: tuple[float, float]
) -> float:
    """Time (s) in `window` where marker `hand` comes nearest, in the yz plane, to the target
    bar's axis at (y, z) = target_bar (m). Stands in for the catch moment when the hand caught
    nothing: the vertex of the least-squares parabola of the squared distance over the nearest
    sample and up to GRASP_FIT samples either side (in the window), so that tracker noise
    moves it little; the nearest sample itself (the earliest on a tie) when that parabola has
    no minimum inside those samples."""
    mask = _window_mask(track, window)
    times = track.time[mask]
    yz = track.point(hand)[mask][:, 1:] - np.asarray(target_bar, dtype=float)
    gap = np.einsum("ij,ij->i", yz, yz)
    k = int(np.argmin(gap))
    lo, hi = max(0, k - GRASP_FIT), min(times.size, k + GRASP_FIT + 1)
    if hi - lo >= 3:
        t = times[lo:hi] - times[k]
        a, b, _ = np.polyfit(t, gap[lo:hi], 2)
        if a > 0:
            vertex = -b / (2 * a)
            if t[0] <= vertex <= t[-1]:
                return float(times[k] + vertex)
    return float(times[k])
