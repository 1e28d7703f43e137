"""Test session set-up: pick the headless GL backend before anything imports MuJoCo."""

import os

if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"  # brachi's own default on a machine with no display

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def learned_overhand():
    """The shipped over-hand scenario learned once per test session (no run folder): its
    `LearnResult`; `.coefficients` catch and hold the target bar."""
    from brachi.config import load_scenario
    from brachi.learning.session import learn

    result = learn(*load_scenario(ROOT / "scenarios" / "overhand.yaml"))
    assert result.success, result.message
    return result
