"""The tracker's zero-phase low-pass (`tracker.filter`): noise down, slow motion kept, no lag."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brachi.config import ConfigError, load_scenario
from brachi.measure.tracking import Record, low_pass, sample

ROOT = Path(__file__).resolve().parents[2]


def swing_record(seconds: float = 4.0, hz: float = 0.6) -> Record:
    """A marker swinging at `hz` (a brachiating hand's few tenths of a hertz), 500 Hz."""
    t = np.arange(int(seconds * 500) + 1) / 500
    a = np.stack([np.sin(2 * np.pi * hz * t), np.cos(2 * np.pi * hz * t), 0 * t], axis=1)
    return Record(time=t, sites={"a": a}, com=np.zeros_like(a))


def test_the_filter_removes_most_noise_and_keeps_a_slow_swing_in_phase() -> None:
    record = swing_record()
    clean = sample(record, ["a"]).points["a"]
    noisy = sample(record, ["a"], noise=0.002, rng=np.random.default_rng(0)).points["a"]
    kept = sample(record, ["a"], noise=0.002, rng=np.random.default_rng(0),
                  cutoff=6.0).points["a"]
    inner = slice(30, -30)  # away from the ends, where any filter guesses
    raw_error = np.std((noisy - clean)[inner])
    filtered_error = np.std((kept - clean)[inner])
    assert raw_error == pytest.approx(0.002, rel=0.1)
    assert filtered_error < 0.5 * raw_error
    smooth = sample(record, ["a"], cutoff=6.0).points["a"]  # no noise: the swing itself
    assert np.max(np.abs(smooth - clean)[inner]) < 1e-3  # no lag, no loss at 0.6 Hz


def test_a_short_track_passes_through() -> None:
    x = np.arange(6.0)[:, None]
    np.testing.assert_array_equal(low_pass(x, 6.0, 60.0), x)


def test_a_filter_at_or_above_half_the_rate_is_an_error() -> None:
    with pytest.raises(ConfigError, match="tracker.filter: 30 Hz must be below half the rate"):
        load_scenario(ROOT / "scenarios" / "overhand.yaml", ["tracker.filter=30"])
