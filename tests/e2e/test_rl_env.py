"""The Gymnasium environment as RL uses it: a control rate, set-point and residual actions,
`check_env` for both, the C step loop against the Python one, the untuned trial from zero
residuals, the reward's bounds, and the keyword arguments' errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import brachi  # noqa: E402
import brachi.envs.gym  # noqa: E402, F401  (registers brachi's ids)
from brachi.config import ConfigError, load_scenario  # noqa: E402
from brachi.envs.reward import EFFORT  # noqa: E402
from brachi.jobs import read_coefficients  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
NOISY = ["tracker.noise=0.002"]


def episode(env, actions, seed: int = 0) -> list[tuple]:
    """(observation, reward, terminated, truncated, info) from reset to the last step, the
    action of step i being actions(i)."""
    obs, info = env.reset(seed=seed)
    steps = [(obs, 0.0, False, False, info)]
    while not (steps[-1][2] or steps[-1][3]):
        steps.append(env.step(actions(len(steps) - 1)))
    return steps


def random_actions(env, seed: int, scale: float = 1.0):
    rng = np.random.default_rng(seed)
    space = env.action_space
    plan = [scale * rng.uniform(space.low, space.high) for _ in range(env.unwrapped.max_steps)]
    return lambda i: plan[i]


def zero(i: int) -> np.ndarray:
    return np.zeros(20)


@pytest.mark.filterwarnings("ignore:.*(symmetric and normalized|infinity)")
@pytest.mark.parametrize("mode", ["setpoints", "residual"])
def test_check_env_passes_for_both_action_modes_at_50_hz(mode: str) -> None:
    env = gymnasium.make("brachi/Overhand-v0", control_hz=50, action_mode=mode)
    sim = env.unwrapped
    assert sim.substeps == 10 and sim.dt == pytest.approx(0.02)
    assert env.action_space.shape == (20,) and env.observation_space.shape == (107,)
    if mode == "residual":
        assert env.action_space.low.tolist() == [-1.0] * 20
    check_env(sim)


def test_zero_residuals_are_brachi_trials_untuned_trial(invoke) -> None:
    """At 50 Hz the residual mode adds an action's offsets to the tree's set-points of every
    physics step, and the episode's steps are the trial's: zero offsets give `brachi
    trial`'s untuned trial to the bit (its closest approach, indices and cost)."""
    trial = invoke("trial", OVERHAND, "--json")
    assert trial.exit_code == 0, trial.output
    trial = json.loads(trial.stdout)
    env = gymnasium.make("brachi/Overhand-v0", control_hz=50, action_mode="residual")
    steps = episode(env, zero)
    mine = steps[-1][4]["trial"]
    assert not trial["caught"] and steps[-1][3]  # a miss: truncated when the window closed
    assert mine["closest_approach"] == trial["closest_approach"]
    assert mine["performance"] == trial["performance"] and mine["cost"] == trial["cost"]
    assert mine["peak_torque"] == trial["peak_torque"]
    # the approach earned 1 - closest / gap (0.40 m); the rest is the (negative) effort
    effort = sum(s[1] for s in steps) - (1 - trial["closest_approach"] / 0.40)
    assert -EFFORT * steps[-1][4]["time"] < effort < 0


@pytest.mark.parametrize("mode", ["setpoints", "residual"])
def test_the_c_engine_is_the_python_step_loop(mode: str) -> None:
    """Random actions at 50 Hz, with tracker noise: the C engine's episode is the Composer
    environment's stepped once per physics step (`engine="python"`), observations to the
    bit, rewards to rounding."""
    make = {"control_hz": 50, "action_mode": mode, "overrides": NOISY}
    fast = gymnasium.make("brachi/Overhand-v0", **make)
    slow = gymnasium.make("brachi/Overhand-v0", engine="python", **make)
    actions = random_actions(fast, seed=3, scale=0.5 if mode == "residual" else 1.0)
    a, b = episode(fast, actions, seed=5), episode(slow, actions, seed=5)
    assert len(a) == len(b) > 300
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1] == pytest.approx(y[1], rel=1e-9, abs=1e-15) and x[2:4] == y[2:4]
    assert a[-1][4] == b[-1][4]  # the judged trial too


def test_a_catch_comes_at_the_same_physics_step_in_both_loops(learned_run: Path) -> None:
    """The learned coefficients' motion with small random residuals: the jaw closes inside
    an action, at the physics step the Python loop finds, and the episode's held catch is
    judged the same."""
    values = read_coefficients(learned_run / "learned.yaml", load_scenario(OVERHAND)[1])
    make = {"control_hz": 50, "action_mode": "residual", "coefficients": values}
    fast = gymnasium.make("brachi/Overhand-v0", **make)
    slow = gymnasium.make("brachi/Overhand-v0", engine="python", **make)
    actions = random_actions(fast, seed=1, scale=0.01)
    a, b = episode(fast, actions), episode(slow, actions)
    catch = a[-1][4]["catch_time"]
    assert catch is not None and catch == b[-1][4]["catch_time"]
    assert round(catch / 0.002) % 10 != 0  # inside an action, not at its start
    assert a[-1][4]["trial"] == b[-1][4]["trial"] and a[-1][4]["trial"]["held"]
    np.testing.assert_array_equal(a[-1][0], b[-1][0])
    assert a[-1][2] and b[-1][2]  # terminated: the held catch judged


def test_the_learned_motion_earns_the_success_bonuses(learned_run: Path) -> None:
    values = read_coefficients(learned_run / "learned.yaml", load_scenario(OVERHAND)[1])
    env = gymnasium.make("brachi/Overhand-v0", action_mode="residual", coefficients=values)
    steps = episode(env, zero)
    trial = steps[-1][4]["trial"]
    assert trial["held"] and all(trial["within_tolerance"].values())
    rewards = [s[1] for s in steps]
    catch = next(i for i, s in enumerate(steps) if s[4]["catch_time"] is not None)
    assert 1 - EFFORT * 0.02 < rewards[catch] < 1.1  # the bonus, and a last bit of approach
    assert 2 - EFFORT * 0.02 <= rewards[-1] < 2  # held, every index in tolerance, the effort
    assert 3.5 < sum(rewards) < 4


def test_returns_stay_within_the_rewards_bounds() -> None:
    env = gymnasium.make("brachi/Overhand-v0", control_hz=25)
    for seed in range(2):
        steps = episode(env, random_actions(env, seed))
        duration = steps[-1][4]["time"]
        total = sum(s[1] for s in steps)
        assert -EFFORT * duration <= total <= 1  # no catch: approach and effort only
        assert all(-EFFORT * 0.04 <= s[1] <= 1 for s in steps)


def test_control_rates() -> None:
    every = gymnasium.make("brachi/Overhand-v0", control_hz=None)
    assert every.unwrapped.substeps == 1 and every.unwrapped.dt == 0.002
    slow = gymnasium.make("brachi/Overhand-v0", control_hz=10)
    slow.reset(seed=0)
    _, _, _, _, info = slow.step(slow.unwrapped.data.ctrl.copy())
    assert info["time"] == pytest.approx(0.1)
    assert slow.unwrapped.max_steps == math.ceil(slow.unwrapped.runner.n_steps / 50)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"contol_hz": 50}, "keyword arguments: contol_hz: unknown argument: expected one of "
                        "control_hz, action_mode, residual_scale, engine"),
    ({"control_hz": 60}, "control_hz: 60 Hz is not the physics rate (500 Hz, trial.timestep "
                         "0.002 s) over a whole number of steps: give one of 500, 250, 125, "
                         "100, 50, 25, 20, 10, 5, ... or None"),
    ({"control_hz": 0}, "control_hz: must be a number of Hz above 0, or None; got 0"),
    ({"control_hz": "50"}, "control_hz: must be a number of Hz above 0, or None; got '50'"),
    ({"action_mode": "torque"}, "action_mode: must be one of 'setpoints', 'residual'; got "
                                "'torque'"),
    ({"engine": "gpu"}, "engine: must be one of 'c', 'python'; got 'gpu'"),
    ({"residual_scale": -0.1}, "residual_scale: must be a number of rad above 0; got -0.1"),
])
def test_bad_keyword_arguments_are_config_errors(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError) as error:
        gymnasium.make("brachi/Overhand-v0", **kwargs)
    assert str(error.value) == message or str(error.value).endswith(message)


def test_every_bad_argument_at_once_and_brachi_load_takes_no_control_rate() -> None:
    with pytest.raises(ConfigError) as error:
        gymnasium.make("brachi/Overhand-v0", speed=2, action_mode="x", residual_scale=0)
    assert [p.path for p in error.value.problems] == ["speed", "action_mode", "residual_scale"]
    with pytest.raises(ConfigError, match="control_hz: unknown argument: expected one of "
                                          "action_mode, residual_scale"):
        brachi.load(OVERHAND, control_hz=50)


def test_brachi_load_takes_residual_actions() -> None:
    env = brachi.load(OVERHAND, action_mode="residual", residual_scale=0.1)
    spec = env.action_spec()
    assert spec.minimum.tolist() == [-1.0] * 20 and spec.maximum.tolist() == [1.0] * 20
    env.reset()
    before = env.physics.data.ctrl.copy()
    step = env.step(np.ones(20))
    # the tree's set-points of step 0 (its posture) plus 0.1 rad
    np.testing.assert_allclose(step.observation["gorilla_ii/servo_setpoints"], before + 0.1,
                               rtol=0, atol=1e-12)
