"""The Composer task of `brachi.load`: one trial, its set-points given step by step.

Each environment step is one physics step (`trial.timestep`) run as `brachi trial` runs it
(`brachi.engine.trial.TrialSchedule` on the same compiled model): the set-points are
applied, MuJoCo steps, the grip check runs; the free hand opens at the behaviour tree's
locomotion start (the step `brachi trial` opens it at), and after a catch by the free hand
the rear hand opens `grip.release_delay` later. What an action is (`brachi.envs.agent`):

    "setpoints": the 20 servo set-points (rad, actuator order); they stay the agent's after
        the catch (a trial freezes them);
    "residual": 20 offsets in [-1, 1], times `residual_scale` rad, added to the behaviour
        tree's set-points at that step (from the catch on, those of the catch, as a trial):
        a zero action is the trial itself.

The reward is `brachi.envs.reward`'s. The episode ends as a trial does, and when the robot
falls:
    a fall (no hand holds; discount 0), or a divergence (an absurd velocity; discount 0);
    `grip.release_delay` + `trial.hold` after a catch: the held catch is judged (discount 0);
    the catch window closing without a catch (the tree's last window + 0.1 s; discount 1,
    a time limit).
"""

from __future__ import annotations

import collections

import mujoco
import numpy as np
from dm_control.composer.observation import observable
from dm_env import specs

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.envs.agent import AgentSchedule, Markers, judge
from brachi.envs.options import RESIDUAL_SCALE
from brachi.envs.reward import Reward
from brachi.sim.robot import SIDES
from brachi.sim.stepper import DIVERGENCE_EVERY, Stepper, diverged
from brachi.sim.task import Brachiation

__all__ = ["TrialTask"]


class TrialTask(Brachiation):
    """A trial of `scenario` and `tree` as a Composer task (see the module's docstring).

    Observables besides the robot's (`brachi.sim.robot.GorillaIIObservables`), all enabled:
    time (1,) s; grip (2,): the bar each hand (left, right) holds, -1 for none; markers
    (M, 3) m: the tracker's markers (`TrialRunner.markers`, world frame) at its rate with
    its noise, unfiltered (`brachi.envs.agent.Markers`); target_bar (2,) m: the target bar's
    axis minus the free hand's grip site, (y, z). coefficients: the tree's (the posture
    reset hangs in, and in residual mode the set-points the offsets are added to).
    """

    def __init__(self, scenario: Scenario, tree: BehaviourTree,
                 posture: dict[str, float] | None = None, *, residual: bool = False,
                 residual_scale: float = RESIDUAL_SCALE,
                 coefficients: dict[str, float] | None = None) -> None:
        super().__init__(scenario, posture)
        self._tree = tree
        self.residual, self.residual_scale = residual, residual_scale
        self._given = dict(coefficients or {})
        self.result: TrialResult | None = None
        self._observables = collections.OrderedDict(
            time=observable.Generic(lambda physics: np.array([physics.data.time])),
            grip=observable.Generic(lambda physics: np.array(
                [self.grip_state.holding[s] for s in SIDES], float)),
            markers=observable.Generic(lambda physics: self._markers.latest.copy()),
            target_bar=observable.Generic(lambda physics: self._target_offset()),
        )
        for item in self._observables.values():
            item.enabled = True

    @property
    def tree(self) -> BehaviourTree:
        return self._tree

    @property
    def task_observables(self) -> collections.OrderedDict:
        return self._observables

    @property
    def runner(self) -> TrialRunner:
        """The trial's facts on this environment's model: joints, markers, steps."""
        return self._runner

    @property
    def catch_time(self) -> float | None:
        """s: when the free hand caught a bar in this episode (None before)."""
        step = self._schedule.catch_step
        return None if step is None else step * self._runner.dt

    def action_spec(self, physics):
        if not self.residual:
            return super().action_spec(physics)
        nu = physics.model.nu
        return specs.BoundedArray((nu,), np.float64, -np.ones(nu), np.ones(nu), "residual")

    # -- composer.Task -------------------------------------------------------------------
    def after_compile(self, physics, random_state) -> None:
        self._grips = None  # a new model
        self._runner = runner = TrialRunner(self.scenario, self._tree, self, physics)
        self._coefficients = runner.coefficients(self._given)
        self._desired = runner.set_points(self._coefficients)
        self._markers = Markers(runner)
        self._reward_terms = Reward(runner)
        self._free_site = runner.data.site_xpos[runner.grips.site[runner.free]]  # a view
        self._step = 0
        self._reward = 0.0

    def initialize_episode(self, physics, random_state) -> None:
        runner = self._runner
        self._stepper = stepper = Stepper(runner.model, runner.data, runner.grips)
        self.grip_state = stepper.hang(self.scenario, self._posture)
        self._check = stepper.check
        stepper.stop = runner.n_steps
        self._schedule = AgentSchedule(runner, stepper, self._desired, self.residual)
        self._schedule.record(0)
        self._step, self._reward, self.result = 0, 0.0, None
        rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
        self._noise_seed = int(rng.integers(2**32))  # the judged trial's tracker noise
        self._markers.reset(self._schedule.sites[0], rng)
        self._reward_terms.reset()

    def before_step(self, physics, action, random_state) -> None:
        action = np.asarray(action, dtype=np.float64)
        self._schedule.act(action * self.residual_scale if self.residual else action)
        physics.set_control(self._schedule.controls(self._step))

    def after_step(self, physics, random_state) -> None:
        runner, stepper, schedule = self._runner, self._stepper, self._schedule
        i = self._step
        schedule.after_step(i, self._check())
        if i % DIVERGENCE_EVERY == 0 and diverged(runner.data):
            stepper.failure = f"simulation diverged at t={runner.data.time:.3f} s"
            stepper.stop = i + 1
        self._step = i = i + 1
        schedule.record(i)  # as a trial records it: before the observables' forward
        self._markers.feed(schedule)
        mujoco.mj_forward(runner.model, runner.data)
        self._reward = self._reward_terms.step(schedule.nearest, self.grip_state,
                                               schedule.torque[i])  # step i - 1's
        if i >= stepper.stop:
            self.result = judge(runner, self._trial_coefficients(), schedule,
                                self.grip_state, stepper.failure, self._noise_seed, i)
            self._reward += Reward.end(self.result)

    def get_reward(self, physics) -> float:
        return self._reward

    def get_discount(self, physics) -> float:
        if self.should_terminate_episode(physics) and (
                self._stepper.none_held or self._schedule.catch_step is not None
                or self._stepper.failure is not None):
            return 0.0
        return 1.0

    def should_terminate_episode(self, physics) -> bool:
        return self._step >= self._stepper.stop

    # -- helpers -------------------------------------------------------------------------
    def _trial_coefficients(self) -> dict[str, float]:
        """What the judged trial names as its coefficients: the tree's in residual mode,
        none in set-point mode (the agent's set-points are no tree's)."""
        return dict(self._coefficients) if self.residual else {}

    def _target_offset(self) -> np.ndarray:
        bar_y, bar_z = self._runner.target_bar
        return np.array([bar_y - self._free_site[1], bar_z - self._free_site[2]])
