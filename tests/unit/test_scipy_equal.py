"""The spline is computed without SciPy (importing scipy.interpolate costs a few tenths of a
second of every command's start) and equals SciPy's to the bit."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from brachi.config import load_behaviour
from brachi.control.spline import Primitive
from brachi.control.trajectory import behaviour_primitive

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


def test_running_a_trial_imports_no_matplotlib() -> None:
    # its import costs tenths of a second that a trial, a learn without its report, never needs
    code = ("import sys; from brachi.config import load_scenario; from brachi.engine.trial import "
            "TrialRunner; import brachi.jobs, brachi.report.meta; "
            f"s, t = load_scenario({str(ROOT / 'scenarios' / 'overhand.yaml')!r}); "
            "TrialRunner(s, t).run(None, seed=0); "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
