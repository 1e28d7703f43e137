"""What both step loops of an episode share: the agent's schedule, the tracker fed from the
trial's own records, the observation's layout and the judging of the episode."""

from __future__ import annotations

import numpy as np

from brachi.engine.result import TrialResult
from brachi.engine.schedule import TrialSchedule
from brachi.engine.trial import TrialRunner
from brachi.measure.tracking import LiveTracker
from brachi.sim.grip import GripState
from brachi.sim.stepper import Stepper

__all__ = ["OBSERVATIONS", "AgentSchedule", "Markers", "judge", "observation_shapes"]

OBSERVATIONS = ("time", "grip", "markers", "target_bar", "gorilla_ii/joints_pos",
                "gorilla_ii/joints_vel", "gorilla_ii/servo_setpoints",
                "gorilla_ii/wrist_force_l", "gorilla_ii/wrist_force_r",
                "gorilla_ii/wrist_torque_l", "gorilla_ii/wrist_torque_r")
"""The observables' names in `brachi.load`'s order (its observation_spec's)."""


def observation_shapes(runner: TrialRunner) -> dict[str, tuple[int, ...]]:
    nu = runner.model.nu
    shapes = {"time": (1,), "grip": (2,), "markers": (len(runner.markers), 3),
              "target_bar": (2,)}
    shapes.update(dict.fromkeys(OBSERVATIONS[4:7], (nu,)))
    shapes.update(dict.fromkeys(OBSERVATIONS[7:], (3,)))
    return shapes


class AgentSchedule(TrialSchedule):
    """A trial's schedule (grips, stop, records) whose set-points are the agent's.

    `act(u)` sets what the steps from now on apply: in set-point mode u itself (rad, also
    after a catch); in residual mode the tree's set-points at each physics step (frozen at
    the catch, as a trial freezes them) plus u (rad). With u = 0 in residual mode the
    set-points are the trial's own, step for step."""

    def __init__(self, runner: TrialRunner, stepper: Stepper, desired: np.ndarray,
                 residual: bool) -> None:
        super().__init__(runner, stepper, desired, keep=False)
        self.residual = residual
        self.u = np.zeros(runner.model.nu) if residual else desired[0].copy()
        self.recorded = -1  # the last step recorded

    def act(self, u: np.ndarray) -> None:
        self.u[:] = u

    def record(self, i: int) -> None:
        """As a trial records step i, once: the C loop records the step it starts from,
        which its caller may have recorded already (before computing its observations)."""
        if i > self.recorded:
            super().record(i)
            self.recorded = i

    def after_step(self, i: int, caught: str | None) -> None:
        """As a trial's, and a fall ends the episode after a catch too (a trial goes on to
        its hold's end)."""
        super().after_step(i, caught)
        if self.stepper.none_held:
            self.stepper.stop = min(self.stepper.stop, i + 1)

    def controls(self, i: int) -> np.ndarray:
        tree = super().controls(i)  # the grips it opens at i, too
        return tree + self.u if self.residual else self.u

    def block(self, a: int, b: int) -> np.ndarray:
        return super().block(a, b) + self.u if self.residual else self.u


class Markers:
    """The `markers` observable: a live tracker (the scenario's rate and noise) fed with the
    marker positions the trial records (`TrialSchedule.sites`, the samples `brachi trial`'s
    tracker interpolates between), so either step loop gives the same samples."""

    def __init__(self, runner: TrialRunner) -> None:
        tracker = runner.scenario.tracker
        self.times = runner.times
        self.tracker = LiveTracker(len(runner.markers), tracker.rate, tracker.noise)
        self._fed = 0

    @property
    def latest(self) -> np.ndarray:
        return self.tracker.latest

    def reset(self, positions: np.ndarray, rng: np.random.Generator) -> None:
        """At the episode's start: `positions`, the markers' (m) that step 0 records."""
        self.tracker.reset(0.0, positions, rng)
        self._fed = 1  # that record

    def feed(self, schedule: TrialSchedule) -> None:
        """Every record made since the last call."""
        update, sites, steps, times = (self.tracker.update, schedule.sites, schedule.steps,
                                       self.times)
        for k in range(self._fed, schedule.k):
            update(float(times[steps[k]]), sites[k])
        self._fed = schedule.k


def judge(runner: TrialRunner, coefficients: dict[str, float], schedule: TrialSchedule,
          state: GripState, failure: str | None, seed: int, last: int) -> TrialResult:
    """The episode as `brachi trial` would report it, its tracker noise drawn from seed."""
    try:
        return runner.measure(coefficients, schedule.desired, schedule, state, failure, seed,
                              False, last)
    except ValueError:  # no tracker sample in the approach window: it fell before
        return runner.measure(coefficients, schedule.desired, schedule, state,
                              failure or "no tracker sample in the approach window", seed,
                              False, last)
