"""A trial's approach to the target bar: its indices, and the steps the tracker reads."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from brachi.measure import indices
from brachi.measure.tracking import Record, Track, sample, sample_times

if TYPE_CHECKING:
    from brachi.engine.trial import TrialRunner

__all__ = ["approach_performance", "trial_performance", "tracked_steps"]


def approach_performance(specs: dict, track: Track, hand: str, span: tuple[float, float],
                         bar: tuple[float, float], catch_time: float | None,
                         free_x: float) -> dict[str, float]:
    """The performance indices of one approach of `hand` to `bar` (y, z) over `span` (s).

    The approach ends at the grasping moment: the catch, or without one the moment the free
    hand came nearest the bar within `span` (where a catch would be). free_x: the hand's x at
    its release, the target point's x.
    """
    grasp = catch_time if catch_time is not None else indices.grasp_moment(
        track, hand, span, bar)
    return indices.evaluate(specs, track, (span[0], grasp), grasp, bar, (free_x, *bar))


def tracked_steps(times: np.ndarray, rate: float) -> np.ndarray:
    """Which physics steps (times, s) a tracker sampling at `rate` (Hz) interpolates between:
    for every sample time, the steps just before (or at) and just after it.

    Linear interpolation (`np.interp`) on these steps alone gives exactly the values it gives
    on every step, for a record of any length starting at times[0], provided the record's
    last step is kept too.
    """
    marks = np.zeros(times.size, dtype=bool)
    at = np.searchsorted(times, sample_times(float(times[0]), float(times[-1]), rate),
                         side="right") - 1
    marks[at] = True
    marks[np.minimum(at + 1, times.size - 1)] = True
    return marks


def trial_performance(runner: TrialRunner, steps: np.ndarray, sites: np.ndarray,
                      com: np.ndarray, catch_time: float | None, end: float,
                      seed: int) -> tuple[Track, dict[str, float]]:
    """The track of a trial's recorded samples (`steps`: their physics steps; `sites` and
    `com`: m) as the runner's tracker sees it (seed: its noise), and the performance indices
    measured on it; end: s, the trial's last step."""
    scenario, markers, hand = runner.scenario, runner.markers, f"hand_{runner.free}"
    record = Record(time=runner.times[steps], sites=dict(
        zip(markers, sites.transpose(1, 0, 2), strict=True)), com=com)
    rng = np.random.default_rng(seed)
    track = sample(record, markers, rate=scenario.tracker.rate, noise=scenario.tracker.noise,
                   rng=rng, cog_model=runner.cog, cutoff=scenario.tracker.filter)
    free_x = float(sites[0, markers.index(hand), 0])
    return track, approach_performance(
        scenario.indices, track, hand, (runner.window[0], min(runner.window[1], end)),
        runner.target_bar, catch_time, free_x)
