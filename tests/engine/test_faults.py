"""A trial whose physics diverges is a failed trial with its reason, not a crash, and MuJoCo's
warnings never leave MUJOCO_LOG.TXT in the user's folder."""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialRunner

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


@pytest.fixture(scope="module")
def runner() -> TrialRunner:
    return TrialRunner(*load_scenario(OVERHAND))


@pytest.fixture
def mujoco_default_handler() -> Iterator[None]:
    """MuJoCo's own warning handler (dm_control replaces it with a logger on import): the
    one that writes MUJOCO_LOG.TXT into the working folder."""
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(None)
    yield
    mujoco.set_mju_user_warning(previous)


def stiffened(runner: TrialRunner, factor: float) -> np.ndarray:
    """Servo gains and torque limits times ``factor``, beyond what the 2 ms step can
    integrate; returns the originals to restore."""
    saved = np.concatenate([runner.model.actuator_gainprm[:, :1], runner.model.actuator_biasprm[
        :, 1:2], runner.model.actuator_forcerange], axis=1)
    runner.model.actuator_gainprm[:, 0] *= factor
    runner.model.actuator_biasprm[:, 1] *= factor
    runner.model.actuator_forcerange[:] *= factor
    return saved


def restore(runner: TrialRunner, saved: np.ndarray) -> None:
    runner.model.actuator_gainprm[:, 0] = saved[:, 0]
    runner.model.actuator_biasprm[:, 1] = saved[:, 1]
    runner.model.actuator_forcerange[:] = saved[:, 2:]


def test_the_default_handler_would_write_the_log(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, mujoco_default_handler: None
) -> None:
    """The check below can fail: without brachi's handler MuJoCo writes the file."""
    monkeypatch.chdir(tmp_path)
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>")
    data = mujoco.MjData(model)
    data.qvel[0] = math.nan
    mujoco.mj_step(model, data)
    assert (tmp_path / "MUJOCO_LOG.TXT").exists()


@pytest.mark.parametrize(("factor", "reason"), [
    (1000.0, "Nan, Inf or huge value in QACC"),  # MuJoCo's instability warning
    (300.0, "simulation diverged at t="),  # no warning, but joints faster than any servo
])
def test_diverging_trial_fails_with_its_reason(
    runner: TrialRunner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    mujoco_default_handler: None, factor: float, reason: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    saved = stiffened(runner, factor)
    try:
        result = runner.run(seed=0)
    finally:
        restore(runner, saved)
    assert result.failure is not None and result.failure.startswith("simulation diverged at t=")
    assert reason in result.failure
    assert not result.success and not result.held
    assert all(math.isnan(v) for v in result.performance.values())
    assert all(math.isfinite(v) for v in result.peak_torque.values())
    assert result.summary()["failure"] == result.failure
    if "QACC" in reason:
        assert len(result.warnings) == 1 and "unstable" in result.warnings[0]
    assert os.listdir(tmp_path) == []  # no MUJOCO_LOG.TXT
    assert mujoco.get_mju_user_warning() is None  # the handler before the trial is back


def test_a_runner_recovers_after_a_diverged_trial(runner: TrialRunner) -> None:
    before = runner.run(seed=0)
    saved = stiffened(runner, 300.0)
    try:
        assert runner.run(seed=0).failure is not None
    finally:
        restore(runner, saved)
    after = runner.run(seed=0)
    assert before.failure is None and after.failure is None and after.warnings == []
    assert after.performance == before.performance


@pytest.mark.parametrize(("factor", "reason"), [
    (1000.0, "Nan, Inf or huge value in QACC"),
    (300.0, "simulation diverged at t="),
])
def test_diverging_continuous_locomotion_stops_with_its_reason(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, mujoco_default_handler: None,
    factor: float, reason: str,
) -> None:
    """The one step loop serves continuous locomotion too: a divergence stops the run with
    its reason, and MuJoCo's warnings are kept, not written to MUJOCO_LOG.TXT."""
    from brachi.engine.continuous import ContinuousRunner

    monkeypatch.chdir(tmp_path)
    # grips that never slip: the stiffened servos would tear both hands off the bar first,
    # and the run would end at that fall
    runner = ContinuousRunner(*load_scenario(
        ROOT / "scenarios" / "continuous.yaml",
        ["ladder.count=3", "continuous.moves=1", "grip.hold_force=1e300"]))
    stiffened(runner, factor)
    result = runner.run_moves(2)
    assert result.failure is not None and result.failure.startswith("simulation diverged at t=")
    assert reason in result.failure and result.stop_reason == result.failure
    assert result.summary()["failure"] == result.failure
    assert not result.fell and result.moves_completed == 0
    if "QACC" in reason:
        assert len(result.warnings) == 1 and "unstable" in result.warnings[0]
        assert result.summary()["warnings"] == result.warnings
    assert os.listdir(tmp_path) == []
    assert mujoco.get_mju_user_warning() is None
