"""The Composer task of `brachi.load`: one trial, its set-points given step by step.

Each environment step is one physics step (`trial.timestep`) run as `brachi trial` runs it
(`brachi.engine.trial.TrialSchedule` on the same compiled model): the action's 20 set-points (rad,
actuator order) are applied, MuJoCo steps, the grip check runs; the free hand opens at the
behaviour tree's locomotion start (the step `brachi trial` opens it at), and after a catch
by the free hand the rear hand opens `grip.release_delay` later. Unlike a trial, the
set-points stay the agent's after the catch (a trial freezes them).

Reward, in the scenario's own terms:
    each step from the free hand's release to the catch: how much nearer (m) the free hand's
    grip site came to the target bar's axis (yz plane), over the gap (m along y) from the
    start bar to the target bar;
    at the last step: 1 for a held catch (`brachi trial`'s caught and held), minus the
    scenario's cost (its indices' errors over their tolerances, as `brachi trial` computes it
    from the tracker, the noise drawn from the episode's random state; at most COST_CAP).

The episode ends as a trial does, and when the robot falls:
    a fall (no hand holds; discount 0);
    `grip.release_delay` + `trial.hold` after a catch: the held catch is judged (discount 0);
    the catch window closing without a catch (the tree's last window + 0.1 s; discount 1,
    a time limit).
"""

from __future__ import annotations

import collections

import mujoco
import numpy as np
from dm_control.composer.observation import observable

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.trial import TrialResult, TrialRunner, TrialSchedule
from brachi.measure.tracking import LiveTracker
from brachi.sim.robot import SIDES
from brachi.sim.stepper import Stepper
from brachi.sim.task import PREFIX, Brachiation

COST_CAP = 10.0  # the cost counted at most: a trial whose indices cannot be measured is inf


class TrialTask(Brachiation):
    """A trial of `scenario` and `tree` as a Composer task (see the module's docstring).

    Observables besides the robot's (`brachi.sim.robot.GorillaIIObservables`), all enabled:
    time (1,) s; grip (2,): the bar each hand (left, right) holds, -1 for none; markers
    (M, 3) m: the tracker's markers (`TrialRunner.markers`, world frame) at its rate with
    its noise, unfiltered; target_bar (2,) m: the target bar's axis minus the free hand's
    grip site, (y, z).
    """

    def __init__(self, scenario: Scenario, tree: BehaviourTree,
                 posture: dict[str, float] | None = None) -> None:
        super().__init__(scenario, posture)
        self._tree = tree
        self.result: TrialResult | None = None
        self._observables = collections.OrderedDict(
            time=observable.Generic(lambda physics: np.array([physics.data.time])),
            grip=observable.Generic(lambda physics: np.array(
                [self.grip_state.holding[s] for s in SIDES], float)),
            markers=observable.Generic(lambda physics: self._tracker.latest.copy()),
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

    # -- composer.Task -------------------------------------------------------------------
    def after_compile(self, physics, random_state) -> None:
        self._grips = None  # a new model
        self._runner = runner = TrialRunner(self.scenario, self._tree, self, physics)
        tracker = self.scenario.tracker
        self._tracker = LiveTracker(len(runner.markers), tracker.rate, tracker.noise)
        self._actions = np.zeros((runner.n_steps + 1, runner.model.nu))
        self._free_site = runner.data.site_xpos[runner.grips.site[runner.free]]  # a view
        self._marker_ids = [runner.model.site(f"{PREFIX}{n}").id for n in runner.markers]
        self._step = 0
        self._reward = 0.0

    def initialize_episode(self, physics, random_state) -> None:
        runner = self._runner
        self._stepper = stepper = Stepper(runner.model, runner.data, runner.grips)
        self.grip_state = stepper.hang(self.scenario, self._posture)
        self._check = stepper.check
        stepper.stop = runner.n_steps
        self._schedule = TrialSchedule(runner, stepper, self._actions, keep=False)
        self._schedule.record(0)
        self._step, self._reward, self.result = 0, 0.0, None
        rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
        self._noise_seed = int(rng.integers(2**32))  # the judged trial's tracker noise
        self._tracker.reset(0.0, self._markers(), rng)
        self._gap = self._free_gap()
        ladder = self.scenario.ladder
        self._span = abs(ladder.axes[ladder.target][0] - ladder.axes[ladder.start][0])

    def before_step(self, physics, action, random_state) -> None:
        i = self._step
        self._actions[i] = action
        self._schedule.controls(i)  # the trial's grip schedule; its set-points are not used
        physics.set_control(action)

    def after_step(self, physics, random_state) -> None:
        runner, stepper, schedule = self._runner, self._stepper, self._schedule
        i = self._step
        approaching = schedule.catch_step is None and i >= schedule.release_step
        schedule.after_step(i, self._check())
        if stepper.none_held:
            stepper.stop = min(stepper.stop, i + 1)  # a fall ends it, after a catch too
        self._step = i = i + 1
        schedule.record(i)  # as a trial records it: before the observables' forward
        mujoco.mj_forward(runner.model, runner.data)
        self._tracker.update(float(runner.data.time), self._markers())
        gap, self._reward = self._free_gap(), 0.0
        if approaching:
            self._reward = (self._gap - gap) / self._span
        self._gap = gap
        if i >= stepper.stop:
            self.result = self._judge(i)
            self._reward += float(self.result.success) - min(self.result.cost, COST_CAP)

    def get_reward(self, physics) -> float:
        return self._reward

    def get_discount(self, physics) -> float:
        if self.should_terminate_episode(physics) and (
                self._stepper.none_held or self._schedule.catch_step is not None):
            return 0.0
        return 1.0

    def should_terminate_episode(self, physics) -> bool:
        return self._step >= self._stepper.stop

    # -- helpers -------------------------------------------------------------------------
    def _judge(self, last: int) -> TrialResult:
        """The episode as `brachi trial` would report it (its coefficients unknown: {})."""
        try:
            return self._runner.measure({}, self._actions, self._schedule, self.grip_state,
                                        None, self._noise_seed, False, last)
        except ValueError:  # no tracker sample in the approach window: it fell before
            return self._runner.measure({}, self._actions, self._schedule, self.grip_state,
                                        "no tracker sample in the approach window",
                                        self._noise_seed, False, last)

    def _markers(self) -> np.ndarray:
        return self._runner.data.site_xpos[self._marker_ids]

    def _target_offset(self) -> np.ndarray:
        bar_y, bar_z = self._runner.target_bar
        return np.array([bar_y - self._free_site[1], bar_z - self._free_site[2]])

    def _free_gap(self) -> float:
        return float(np.hypot(*self._target_offset()))
