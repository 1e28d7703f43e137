"""The spline and the tracker's filter are computed without SciPy (importing scipy.interpolate
and scipy.signal costs a second of every command's start) and equal SciPy's to the bit."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.signal import butter as scipy_butter
from scipy.signal import filtfilt as scipy_filtfilt

from brachi.config import load_behaviour
from brachi.control.spline import Primitive
from brachi.control.trajectory import behaviour_primitive
from brachi.measure import butterworth
from brachi.measure.butterworth import butter, filtfilt

ROOT = Path(__file__).resolve().parents[2]


def _knots(rng: np.random.Generator, k: int, channels: int) -> tuple[np.ndarray, np.ndarray]:
    # gaps up to 3 s: a gap above the unit end rows makes the solver swap rows
    t = np.cumsum(rng.uniform(0.01, 3.0, k)) - rng.uniform(0.0, 2.0)
    y = rng.normal(size=(k, channels)) if channels else rng.normal(size=k)
    return t, y


@pytest.mark.parametrize("seed", range(15))
def test_the_spline_and_its_velocity_are_scipys_clamped_cubic_spline(seed: int) -> None:
    rng = np.random.default_rng(seed)
    t, y = _knots(rng, int(rng.integers(2, 10)), int(rng.integers(0, 4)))
    prim = Primitive(t, y)
    spline = CubicSpline(t, y, axis=0, bc_type="clamped", extrapolate=False)
    at = np.concatenate([np.linspace(t[0] - 1, t[-1] + 1, 901), t])
    inside = np.clip(at, t[0], t[-1])
    np.testing.assert_array_equal(prim(at), spline(inside))
    moving = ((at >= t[0]) & (at <= t[-1])).reshape((-1,) + (1,) * (y.ndim - 1))
    np.testing.assert_array_equal(prim.derivative(at),
                                  np.where(moving, spline.derivative()(inside), 0.0))


def test_every_shipped_primitive_is_scipys_spline() -> None:
    checked = 0
    for path in sorted((ROOT / "behaviours").glob("*.yaml")):
        tree = load_behaviour(path)
        for behaviour in (b for c in tree.coordinators.values() for b in c.behaviours.values()):
            prim = behaviour_primitive(behaviour, list(tree.joint_groups[behaviour.group]))
            at = np.linspace(prim.start, prim.end, 1001)
            spline = CubicSpline(prim.times, prim.values, axis=0, bc_type="clamped")
            np.testing.assert_array_equal(prim(at), spline(at))
            checked += 1
    assert checked >= 10


@pytest.mark.parametrize("seed", range(15))
def test_the_filter_is_scipys_butter_and_filtfilt(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rate = float(rng.choice([30.0, 60.0, 100.0, 120.0]))
    order = int(rng.integers(1, 5))
    wn = rng.uniform(0.5, 0.95 * rate / 2) / (rate / 2)
    b, a = butter(order, wn)
    sb, sa = scipy_butter(order, wn)
    np.testing.assert_array_equal(b, sb)
    np.testing.assert_array_equal(a, sa)
    x = rng.normal(size=(int(rng.integers(3 * (order + 1) + 1, 500)), int(rng.integers(1, 31))))
    np.testing.assert_array_equal(filtfilt(b, a, x), scipy_filtfilt(sb, sa, x, axis=0))
    np.testing.assert_array_equal(filtfilt(b, a, x[:, 0]), scipy_filtfilt(sb, sa, x[:, 0]))


def test_the_filter_runs_scipys_c_loop_and_the_numpy_recurrence_gives_its_numbers(
        monkeypatch: pytest.MonkeyPatch) -> None:
    assert butterworth.c_loop() is not None  # scipy is a dependency: its loop loads
    rng = np.random.default_rng(7)
    b, a = butter(2, 6.0 / 30.0)
    x = rng.normal(size=(460, 51))
    fast = filtfilt(b, a, x)
    monkeypatch.setattr(butterworth, "c_loop", lambda: None)
    np.testing.assert_array_equal(filtfilt(b, a, x), fast)
    np.testing.assert_array_equal(filtfilt(b, a, x[:, 3]), scipy_filtfilt(b, a, x[:, 3]))


def test_a_track_no_longer_than_the_padding_is_refused() -> None:
    b, a = butter(2, 0.2)
    with pytest.raises(ValueError, match="longer than the padding"):
        filtfilt(b, a, np.zeros((9, 1)))


def test_running_a_trial_imports_no_scipy_and_no_matplotlib() -> None:
    # their imports cost seconds; the filter's C loop is loaded from its file alone
    code = ("import sys; from brachi.config import load_scenario; from brachi.engine.trial import "
            "TrialRunner; import brachi.jobs, brachi.report.meta; "
            f"s, t = load_scenario({str(ROOT / 'scenarios' / 'overhand.yaml')!r}); "
            "TrialRunner(s, t).run(None, seed=0); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('scipy', 'matplotlib')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
