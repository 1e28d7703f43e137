"""brachi from Gymnasium: the registered ids, `check_env`, seeding, brachi without
Gymnasium, and examples/gym_learned.py catching at the physics step `brachi trial` does."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import brachi.envs.gym  # noqa: E402, F401  (registers brachi's ids)

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
EXAMPLE = ROOT / "examples" / "gym_learned.py"


def python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


@pytest.mark.filterwarnings("ignore:.*(symmetric and normalized|infinity)")
@pytest.mark.parametrize("env_id", ["brachi/Overhand-v0", "brachi/Sidehand-v0"])
def test_check_env_passes(env_id: str) -> None:
    env = gymnasium.make(env_id)
    assert env.action_space.shape == (20,) and env.observation_space.shape == (107,)
    np.testing.assert_array_equal(env.action_space.low[:2], [-1.2, -0.6])  # the joint ranges
    check_env(env.unwrapped)


def test_a_scenario_file_with_overrides_and_a_dict_of_observations() -> None:
    env = gymnasium.make("brachi/Scenario-v0", scenario=str(OVERHAND),
                         overrides=["trial.timestep=0.001"], flatten=False)
    obs, info = env.reset(seed=1)
    assert set(obs) == set(env.observation_space.spaces) and obs["markers"].shape == (10, 3)
    obs, reward, terminated, truncated, info = env.step(obs["gorilla_ii/servo_setpoints"])
    # 50 Hz: 20 physics steps of 1 ms
    assert env.unwrapped.substeps == 20 and info["catch_time"] is None
    assert info["time"] == pytest.approx(0.02) and obs["time"][0] == info["time"]
    assert -0.1 * 0.02 < reward < 0 and not (terminated or truncated)  # the effort alone


def test_one_seed_one_episode() -> None:
    noisy = ["tracker.noise=0.002"]

    def markers(seed: int) -> np.ndarray:
        env = gymnasium.make("brachi/Overhand-v0", overrides=noisy)
        obs, _ = env.reset(seed=seed)
        for _ in range(20):
            obs, *_ = env.step(env.unwrapped.data.ctrl.copy())
        return obs

    np.testing.assert_array_equal(markers(7), markers(7))
    assert not np.array_equal(markers(7), markers(8))


def test_import_brachi_leaves_gymnasium_alone_and_its_gym_module_registers_the_ids() -> None:
    out = python("import sys, brachi; print('gymnasium' in sys.modules); import brachi.envs.gym; "
                 "import gymnasium; "
                 "print(sorted(k for k in gymnasium.registry if k.startswith('brachi/')))")
    assert out.stdout.split("\n")[:2] == [
        "False", "['brachi/Overhand-v0', 'brachi/Scenario-v0', 'brachi/Sidehand-v0']"], out


def test_gymnasium_imports_the_registering_module_itself() -> None:
    out = python("import gymnasium; env = gymnasium.make('brachi.envs.gym:brachi/Overhand-v0'); "
                 "print(env.action_space.shape)")
    assert out.stdout.strip() == "(20,)", out.stderr


def test_without_gymnasium_brachi_works_and_the_gym_env_says_how_to_get_it() -> None:
    out = python(f"import sys; sys.modules['gymnasium'] = None; import brachi; "
                 f"env = brachi.load({str(OVERHAND)!r}); env.reset(); print('loaded'); "
                 f"import brachi.envs.gym")
    assert out.stdout.strip() == "loaded"
    assert "ImportError: brachi's Gymnasium environment needs Gymnasium: pip install " \
           "'brachi[gym]'" in out.stderr


def test_the_example_catches_at_brachi_trials_physics_step(learned_run: Path, invoke) -> None:
    spec = importlib.util.spec_from_file_location("gym_learned", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    learned = learned_run / "learned.yaml"
    episode, total, terminated = example.main([str(OVERHAND), str(learned)])
    trial = invoke("trial", OVERHAND, "--coefficients", learned, "--json")
    assert trial.exit_code == 0, trial.output
    trial = json.loads(trial.stdout)
    assert trial["caught"] and trial["held"] and episode["held"]
    assert episode["catch_time"] == trial["catch_time"]  # the same physics step
    assert episode["cost"] == trial["cost"] and episode["performance"] == trial["performance"]
    # held (1 + 1) in tolerance (1), nearer the bar (below 1), less the effort
    assert all(trial["within_tolerance"].values())
    assert terminated and 3 < total < 4
