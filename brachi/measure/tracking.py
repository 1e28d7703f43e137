"""The motion tracker: marker positions sampled like the paper's 60 Hz camera system.

A trial's physics is recorded as a `Record` (every physics step). `sample` turns it into a
`Track`: what the paper's Quick MAG System saw: the markers at the tracker rate, optionally
with Gaussian noise, plus the centre of gravity estimated from the (noisy) markers by a
`CogModel`, and the simulator's true centre of mass kept beside it for comparison.

The `CogModel` follows the paper's assumptions (Kajima et al. 2003, "Measuring points"): the
supporting arm's elbow is straight, both legs move together, the shoulder joints sit at one
point. Each body segment's mass sits at a fixed fraction of the way between two markers; the
legs may be given once and mirrored (the right leg is the left translated sideways). Its
numbers come from the robot model: see `brachi.sim.cog_model`.

Units: seconds, metres, kilograms. numpy only.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import butter, filtfilt

__all__ = [
    "COG",
    "COM",
    "DERIVED_POINTS",
    "CogModel",
    "LiveTracker",
    "Mirror",
    "Record",
    "Segment",
    "Track",
    "sample",
    "sample_times",
]

COG = "cog"
"""Track point name of the tracker's estimated centre of gravity."""
COM = "com"
"""Track point name of the simulator's true centre of mass."""

DERIVED_POINTS: dict[str, tuple[str, str]] = {"shoulders": ("shoulder_l", "shoulder_r")}
"""Derived point -> the two markers it is the midpoint of. ``shoulders``: the paper takes the
shoulder joints to sit at one point."""


def _frozen_array(value: object, shape: tuple[int | None, ...], what: str) -> np.ndarray:
    arr = np.array(value, dtype=float)  # a copy: the caller's array stays theirs
    if arr.ndim != len(shape) or any(
        n is not None and n != m for n, m in zip(shape, arr.shape, strict=True)
    ):
        want = "(" + ", ".join("N" if n is None else str(n) for n in shape) + ")"
        raise ValueError(f"{what}: expected shape {want}, got {arr.shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class Record:
    """One trial at physics rate.

    time: (T,) s, strictly increasing; sites: marker name -> (T, 3) world positions, m;
    com: (T, 3) true centre of mass of the robot, m. Arrays are copied and made read-only.
    """

    time: np.ndarray
    sites: Mapping[str, np.ndarray]
    com: np.ndarray

    def __post_init__(self) -> None:
        time = _frozen_array(self.time, (None,), "time")
        if time.size < 1:
            raise ValueError("time: a record needs at least one sample")
        if not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
            raise ValueError("time: must be finite and strictly increasing")
        n = time.size
        sites = {
            name: _frozen_array(pos, (n, 3), f"sites[{name!r}]") for name, pos in self.sites.items()
        }
        for name in (COG, COM):
            if name in sites:
                raise ValueError(f"sites: {name!r} is reserved for the centre of mass/gravity")
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "sites", sites)
        object.__setattr__(self, "com", _frozen_array(self.com, (n, 3), "com"))


@dataclass(frozen=True)
class Track:
    """What the tracker saw.

    time: (K,) s, the sample times k / rate; points: name -> (K, 3) m: the tracked markers
    (noisy), ``cog`` (centre of gravity estimated from the noisy markers, when the sampler had
    a `CogModel`) and ``com`` (the true centre of mass, without noise).
    """

    time: np.ndarray
    points: Mapping[str, np.ndarray]

    def __post_init__(self) -> None:
        time = _frozen_array(self.time, (None,), "time")
        if not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
            raise ValueError("time: must be finite and strictly increasing")
        points = {
            name: _frozen_array(pos, (time.size, 3), f"points[{name!r}]")
            for name, pos in self.points.items()
        }
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "points", points)

    def nearest(self, t: float) -> int:
        """Index of the sample nearest to time t (s); the earlier one on a tie."""
        if self.time.size == 0:
            raise ValueError("the track has no samples")
        if not math.isfinite(t):
            raise ValueError(f"time must be finite, got {t!r}")
        return int(np.argmin(np.abs(self.time - t)))

    def at(self, name: str, t: float) -> np.ndarray:
        """The 3-vector (m) of point `name` at time t (s), linear between the two samples
        around t (the end sample outside the track's span)."""
        values = self.point(name)
        return np.array([np.interp(t, self.time, values[:, j]) for j in range(3)])

    def point(self, name: str) -> np.ndarray:
        """The (K, 3) positions (m) of a point, with a clear error if it was not tracked."""
        try:
            return self.points[name]
        except KeyError:
            hint = " (was sample() given a cog_model?)" if name == COG else ""
            raise KeyError(
                f"the track has no point {name!r}{hint}; it has {sorted(self.points)}"
            ) from None


# --------------------------------------------------------------------------- centre of gravity


@dataclass(frozen=True)
class Segment:
    """A body segment of `mass` kg whose centre lies at a + frac * (b - a).

    a, b: marker names or a derived point (see `DERIVED_POINTS`); frac: dimensionless.
    """

    a: str
    b: str
    mass: float
    frac: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass >= 0):
            raise ValueError(f"Segment {self.a}->{self.b}: mass must be >= 0 kg, got {self.mass}")
        if not math.isfinite(self.frac):
            raise ValueError(f"Segment {self.a}->{self.b}: frac must be finite, got {self.frac}")


@dataclass(frozen=True)
class Mirror:
    """Segments counted twice: as given (the left leg) and translated by `offset` m along the
    unit vector from marker `lat_a` to marker `lat_b` (the right leg).

    The paper assumes both legs move together, so one leg's markers place both.
    """

    segments: tuple[Segment, ...]
    offset: float
    lat_a: str = "shoulder_l"
    lat_b: str = "shoulder_r"

    def __post_init__(self) -> None:
        object.__setattr__(self, "segments", tuple(self.segments))
        if not math.isfinite(self.offset):
            raise ValueError(f"Mirror: offset must be finite, got {self.offset}")


@dataclass(frozen=True)
class CogModel:
    """Centre of gravity from marker positions: the mass-weighted mean of segment centres.

    segments: counted once; mirror: optional segments counted twice (see `Mirror`).
    """

    segments: tuple[Segment, ...]
    mirror: Mirror | None = None
    markers: tuple[str, ...] = field(init=False)
    """Every marker the estimate reads (derived points expanded), in first-use order."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "segments", tuple(self.segments))
        if self.total_mass <= 0:
            raise ValueError("CogModel: the segments must have a positive total mass")
        names: list[str] = []
        for seg in self._all_segments():
            names += [seg.a, seg.b]
        if self.mirror is not None:
            names += [self.mirror.lat_a, self.mirror.lat_b]
        expanded: dict[str, None] = {}
        for name in names:
            for marker in DERIVED_POINTS.get(name, (name,)):
                expanded.setdefault(marker, None)
        object.__setattr__(self, "markers", tuple(expanded))

    def _all_segments(self) -> tuple[Segment, ...]:
        return self.segments + (self.mirror.segments if self.mirror else ())

    @property
    def total_mass(self) -> float:
        """kg: every segment, mirrored ones twice."""
        mirrored = sum(s.mass for s in self.mirror.segments) if self.mirror else 0.0
        return float(sum(s.mass for s in self.segments) + 2.0 * mirrored)

    def estimate(self, points: Mapping[str, np.ndarray]) -> np.ndarray:
        """Centre of gravity (m) from marker positions.

        points: marker name -> (..., 3) positions, m (e.g. (K, 3) over a track). Returns the
        (..., 3) mass-weighted mean of the segment centres.
        """
        missing = [m for m in self.markers if m not in points]
        if missing:
            raise KeyError(f"CogModel needs markers {missing}; got {sorted(points)}")

        def at(name: str) -> np.ndarray:
            if name in DERIVED_POINTS and name not in points:
                p, q = DERIVED_POINTS[name]
                return 0.5 * (np.asarray(points[p], float) + np.asarray(points[q], float))
            return np.asarray(points[name], dtype=float)

        def centre(seg: Segment) -> np.ndarray:
            a = at(seg.a)
            return a + seg.frac * (at(seg.b) - a)

        moment = sum(seg.mass * centre(seg) for seg in self.segments)
        if self.mirror is not None and self.mirror.segments:
            lateral = at(self.mirror.lat_b) - at(self.mirror.lat_a)
            length = np.linalg.norm(lateral, axis=-1, keepdims=True)
            unit = lateral / np.where(length > 0, length, 1.0)
            shift = self.mirror.offset * unit
            for seg in self.mirror.segments:
                moment = moment + seg.mass * (2.0 * centre(seg) + shift)
        return np.asarray(moment) / self.total_mass


# --------------------------------------------------------------------------- the sampler


def sample_times(t_start: float, t_end: float, rate: float) -> np.ndarray:
    """Tracker times k / rate (s) for every integer k with t_start <= k / rate <= t_end.

    A time within 1e-9 of a sample period outside the range still counts, so that a record
    whose last step lands a rounding error short of, say, 2 s keeps its sample at 2 s.
    """
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"rate must be a positive number of Hz, got {rate!r}")
    eps = 1e-9
    k0 = math.ceil(t_start * rate - eps)
    k1 = math.floor(t_end * rate + eps)
    return np.arange(k0, k1 + 1, dtype=float) / rate


class LiveTracker:
    """The tracker beside a running simulation: each sample k / rate (s) is the markers'
    positions (m) interpolated between the two physics states around it plus the noise (m,
    std) `sample` adds, held until the next sample. Without `sample`'s zero-phase filter,
    which needs the samples to come."""

    def __init__(self, markers: int, rate: float, noise: float) -> None:
        self.rate, self.noise = rate, noise
        self.latest = np.zeros((markers, 3))
        self._rng: np.random.Generator | None = None
        self._time, self._positions, self._next = 0.0, self.latest.copy(), 0

    def reset(self, time: float, positions: np.ndarray, rng: np.random.Generator) -> None:
        """Start at `time` (s); the sample there, if any, is taken now."""
        self._rng, self._time, self._positions = rng, time, np.array(positions, float)
        self._next = math.ceil(time * self.rate - 1e-9)
        self.update(time, positions)

    def update(self, time: float, positions: np.ndarray) -> None:
        """The physics state at `time` (s, not before the last): the samples up to it."""
        previous, span = self._positions, time - self._time
        while self._next / self.rate <= time + 1e-9:  # `sample_times`' rounding
            at = self._next / self.rate - self._time
            pos = previous + (at / span if span > 0 else 1.0) * (positions - previous)
            if self.noise > 0:
                pos = pos + self._rng.normal(0.0, self.noise, size=pos.shape)
            self.latest = pos
            self._next += 1
        self._time, self._positions = time, np.array(positions, float)


def _interp(time: np.ndarray, t: np.ndarray, values: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(t, time, values[:, j]) for j in range(values.shape[1])], axis=1)


def sample(
    record: Record,
    markers: Iterable[str],
    rate: float = 60.0,
    noise: float = 0.0,
    rng: np.random.Generator | None = None,
    cog_model: CogModel | None = None,
    cutoff: float | None = None,
) -> Track:
    """Sample a record like the tracker.

    record: the trial at physics rate; markers: marker names to follow; rate: Hz; noise: m,
    std of independent Gaussian noise on each coordinate of each marker sample, drawn from
    `rng` (required when noise > 0) marker by marker in the order followed; cog_model: when
    given, the track gets ``cog`` estimated from the noisy markers. The markers the model reads
    are followed too (after `markers`, noisy like them) so the estimate only sees what a
    tracker would see. ``com`` is the record's true centre of mass, without noise.

    Samples are taken at t = k / rate for every integer k with t inside the record, by linear
    interpolation between physics samples. cutoff (Hz): each marker's noisy samples are then
    low-passed, zero-phase (`low_pass`), before anything reads them.
    """
    if not (math.isfinite(noise) and noise >= 0):
        raise ValueError(f"noise must be >= 0 m, got {noise!r}")
    if noise > 0 and rng is None:
        raise ValueError("noise > 0 needs a np.random.Generator (rng)")
    followed: dict[str, None] = dict.fromkeys(markers)
    if cog_model is not None:
        followed.update(dict.fromkeys(cog_model.markers))
    for name in followed:
        if name in (COG, COM):
            raise ValueError(f"markers: {name!r} is not a marker (it is computed)")
        if name not in record.sites:
            raise KeyError(f"marker {name!r} is not in the record; it has {sorted(record.sites)}")

    t = sample_times(float(record.time[0]), float(record.time[-1]), rate)
    points: dict[str, np.ndarray] = {}
    for name in followed:
        pos = _interp(record.time, t, record.sites[name])
        if noise > 0:
            pos = pos + rng.normal(0.0, noise, size=pos.shape)
        points[name] = pos
    if cutoff is not None and points:
        # One pass over all markers' columns: each column is filtered on its own.
        filtered = low_pass(np.concatenate(list(points.values()), axis=1), cutoff, rate)
        widths = np.cumsum([p.shape[1] for p in points.values()])[:-1]
        points = dict(zip(points, np.split(filtered, widths, axis=1), strict=True))
    if cog_model is not None:
        points[COG] = cog_model.estimate(points)
    points[COM] = _interp(record.time, t, record.com)
    return Track(time=t, points=points)


def low_pass(samples: np.ndarray, cutoff: float, rate: float) -> np.ndarray:
    """`samples` (time along axis 0) through a 2nd-order Butterworth low-pass at `cutoff` Hz,
    run forward and back (no lag, as an offline motion-capture filter). Tracks too short
    for the filter's padding are returned as they are."""
    b, a = _butterworth(cutoff, rate)
    if len(samples) <= 3 * max(len(a), len(b)):
        return samples
    return filtfilt(b, a, samples, axis=0)


@functools.cache
def _butterworth(cutoff: float, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """The 2nd-order low-pass's coefficients, designed once for each cut-off and rate."""
    return butter(2, cutoff / (rate / 2))
