"""`brachi.load`'s environment: its observables, reward and termination, dm_env's own
conformance tests, and an episode driven by the tree's set-points being the trial itself."""

from __future__ import annotations

import unittest
from pathlib import Path

import numpy as np
import pytest
from dm_env import test_utils

import brachi
from brachi.config import load_scenario
from brachi.control import desired_trajectories, resolve_coefficients
from brachi.engine.trial import CATCH_LATE, TrialRunner
from brachi.envs.reward import EFFORT

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SLIPPING = ["grip.hold_force=50"]  # both grips slip at once: the robot falls in a few steps

SHAPES = {
    "time": (1,),
    "grip": (2,),
    "markers": (10, 3),
    "target_bar": (2,),
    "gorilla_ii/joints_pos": (20,),
    "gorilla_ii/joints_vel": (20,),
    "gorilla_ii/servo_setpoints": (20,),
    "gorilla_ii/wrist_force_l": (3,),
    "gorilla_ii/wrist_force_r": (3,),
    "gorilla_ii/wrist_torque_l": (3,),
    "gorilla_ii/wrist_torque_r": (3,),
}


def run_episode(env, actions) -> list:
    """Every TimeStep from reset to the last, the action of step i being actions(i, env)."""
    steps = [env.reset()]
    while not steps[-1].last():
        steps.append(env.step(actions(len(steps) - 1, env)))
    return steps


def hold_posture(i, env) -> np.ndarray:
    return env.physics.data.ctrl.copy()


def test_observation_spec_lists_every_observable_with_its_shape() -> None:
    env = brachi.load(OVERHAND)
    assert {k: v.shape for k, v in env.observation_spec().items()} == SHAPES
    first = env.reset().observation
    assert {k: v.shape for k, v in first.items()} == SHAPES
    assert first["time"][0] == 0.0 and first["grip"].tolist() == [0, 0]  # both on bar 0
    np.testing.assert_allclose(first["target_bar"], [0.40, 0.0], atol=1e-9)  # bar 1 ahead


def test_observables_read_the_physics_after_the_step() -> None:
    env = brachi.load(OVERHAND)
    env.reset()
    action = env.physics.data.ctrl.copy()
    action[0] += 0.1
    obs = env.step(action).observation
    robot = env.task.robot
    joints = [a.joint for a in robot.actuators]
    np.testing.assert_array_equal(obs["gorilla_ii/servo_setpoints"], action)
    np.testing.assert_array_equal(obs["gorilla_ii/joints_pos"], env.physics.bind(joints).qpos)
    np.testing.assert_array_equal(obs["gorilla_ii/joints_vel"], env.physics.bind(joints).qvel)
    force = robot.mjcf_model.find("sensor", "wrist_force_l")
    np.testing.assert_array_equal(obs["gorilla_ii/wrist_force_l"],
                                  env.physics.bind(force).sensordata)
    assert obs["time"][0] == pytest.approx(0.002)


def test_markers_come_at_the_tracker_rate_with_its_noise() -> None:
    env = brachi.load(OVERHAND, ["tracker.noise=0.002"])
    steps = run_steps(env, 100)  # 0.2 s: 12 samples of the 60 Hz tracker after t = 0
    markers = [s.observation["markers"] for s in steps]
    changes = sum(not np.array_equal(a, b) for a, b in zip(markers, markers[1:], strict=False))
    assert changes == 12
    sites = env.physics.named.data.site_xpos
    true = np.array([sites[f"gorilla_ii/{m}"] for m in env.task.runner.markers])
    error = markers[-1] - true
    assert 0 < np.abs(error).max() < 0.02  # noisy, by millimetres
    again = run_steps(brachi.load(OVERHAND, ["tracker.noise=0.002"]), 100)
    np.testing.assert_array_equal(again[-1].observation["markers"], markers[-1])  # one seed


def run_steps(env, n: int) -> list:
    steps = [env.reset()]
    for _ in range(n):
        steps.append(env.step(env.physics.data.ctrl.copy()))
    return steps


def test_a_fall_ends_the_episode_with_discount_0() -> None:
    env = brachi.load(OVERHAND, SLIPPING)
    steps = run_episode(env, hold_posture)
    last = steps[-1]
    assert len(steps) < 50 and last.discount == 0.0
    assert last.observation["grip"].tolist() == [-1, -1]
    assert not env.task.result.held
    # before the release nothing but the effort: the servos' torque, never above its limit
    assert all(-EFFORT * 0.002 <= s.reward <= 0 for s in steps[1:])
    assert all(s.discount == 1.0 for s in steps[1:-1])


def test_the_untuned_episode_is_the_untuned_trial() -> None:
    """Set-points from the tree at every step: the episode is `brachi trial`'s, to the
    cost; the catch window closes without a catch (discount 1: a time limit)."""
    scenario, tree = load_scenario(OVERHAND)
    trial = TrialRunner(scenario, tree).run(seed=scenario.seed)
    env = brachi.load(OVERHAND)
    runner = env.task.runner
    desired = desired_trajectories(tree, runner.joints, resolve_coefficients(scenario, tree),
                                   runner.times)
    steps = run_episode(env, lambda i, _: desired[i])
    result = env.task.result
    assert not trial.caught and not result.caught and result.catch_time is None
    assert result.performance == trial.performance and result.cost == trial.cost
    end = steps[-1].observation["time"][0]  # one step after the window closes, as a trial
    assert steps[-1].discount == 1.0 and 0 < end - (runner.window[1] + CATCH_LATE) <= 2 * 0.002
    rewards = [s.reward for s in steps[1:]]
    release = runner.locomotion_start
    assert all(-EFFORT * 0.002 <= r <= 0 for s, r in zip(steps[1:], rewards, strict=True)
               if s.observation["time"][0] <= release)  # only the effort before the release
    # the approach sums to 1 - closest approach / gap (0.40 m), the effort is what is left
    effort = sum(rewards) - (1 - trial.closest_approach / 0.40)
    assert -EFFORT * end < effort < 0


class TestLoadIsADmEnv(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """dm_env's conformance tests on `brachi.load` as shipped."""

    def make_object_under_test(self):
        return brachi.load(OVERHAND)


class TestLoadEndsEpisodesAsADmEnv(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """The same, with grips that slip: episodes end (in a fall) within the action sequence."""

    def make_object_under_test(self):
        return brachi.load(OVERHAND, SLIPPING)

    def make_action_sequence(self):
        posture = self.environment.physics.data.ctrl.copy()
        for _ in range(30):
            yield posture
