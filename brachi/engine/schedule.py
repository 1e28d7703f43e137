"""A trial's side of the step loop (`TrialSchedule`): grips, set-points and what is recorded."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from brachi.engine.result import TrialResult
from brachi.sim.grip import NO_BAR, CatchMeter
from brachi.sim.stepper import Stepper

if TYPE_CHECKING:
    from brachi.engine.trial import TrialRunner

__all__ = ["NEAR_TIE", "TrialSchedule"]

NEAR_TIE = 1e-9  # relative: squared distances this close to a chunk's least are recomputed


class TrialSchedule:
    """A trial's side of the step loop: the free hand lets go at the locomotion start; a
    catch by the free hand's jaw freezes the set-points, the rear hand lets go
    `grip.release_delay` later and the trial stops `trial.hold` after that; without a catch
    it stops one step after the window closes or the robot falls. Records the markers at
    the tracked steps, the torques at every step, and the approach to the target bar."""

    def __init__(self, runner: TrialRunner, stepper: Stepper, desired: np.ndarray,
                 keep: bool) -> None:
        model, data, n = runner.model, runner.data, runner.n_steps
        self.runner, self.stepper, self.desired = runner, stepper, desired
        self.data, self.state, self.grips = data, stepper.state, runner.grips
        self.sites = np.empty((n + 1, len(runner.site_ids), 3))
        self.com = np.empty((n + 1, 3))
        self.steps = np.empty(n + 1, dtype=int)  # the physics step of each recorded sample
        self.torque = np.empty((n + 1, model.nu))
        self.actual = np.empty((n + 1, model.nu)) if keep else None
        self.qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        self.speed = np.zeros(model.nu)
        # MjData's arrays, taken once (each attribute access makes a new view)
        self.qvel, self.dof = data.qvel, runner.dof_index
        self.site_xpos, self.subtree_com = data.site_xpos, data.subtree_com
        self.actuator_force = data.actuator_force
        self.k = 0  # recorded samples
        self.release_step = int(round(runner.locomotion_start / runner.dt))
        self.catch_step: int | None = None
        self.rear_release_step: int | None = None
        self.hold_steps = int(round(runner.scenario.trial.hold / runner.dt))
        self.delay_steps = int(round(runner.scenario.grip.release_delay / runner.dt))
        self.meter: CatchMeter | None = None
        self.approach_speed = self.misaligned = None
        self.grip_site = data.site_xpos[runner.grips.site[runner.free]]
        self.nearest = math.inf  # squared distance, m^2, of the free grip site to the target

    def record(self, i: int) -> None:
        runner, data = self.runner, self.data
        if runner.tracked[i] or i >= self.stepper.stop:
            k = self.k
            self.sites[k] = self.site_xpos[runner.site_ids]
            self.com[k] = self.subtree_com[runner.torso]
            self.steps[k] = i
            self.k = k + 1
        self.torque[i] = self.actuator_force
        if self.actual is not None:
            self.actual[i] = data.qpos[self.qadr]

    def controls(self, i: int) -> np.ndarray:
        if i == self.release_step:
            self.stepper.open(self.runner.free)
        support = self.runner.support
        if i == self.rear_release_step and self.state.holding[support] != NO_BAR:
            self.stepper.open(support)
        # after the catch the set-points stay where they were
        return self.desired[i if self.catch_step is None else self.catch_step]

    def after_step(self, i: int, caught: str | None) -> None:
        runner, data = self.runner, self.data
        np.maximum(self.speed, np.abs(self.qvel[self.dof]), out=self.speed)
        if self.meter is not None and not self.meter.done:
            self.meter.step(data)
        if self.catch_step is not None or i < self.release_step:
            return
        grip_site, (bar_y, bar_z) = self.grip_site, runner.target_bar
        gap = (grip_site[1] - bar_y) ** 2 + (grip_site[2] - bar_z) ** 2
        if gap < self.nearest:
            self.nearest, self.approach_speed = gap, self.grips.speed(runner.model, data,
                                                                      runner.free)
            self.misaligned = self.grips.misalignment(data, runner.free)
        if caught == runner.free:
            self.catch_step = i + 1
            self.rear_release_step = self.catch_step + self.delay_steps
            self.stepper.stop = min(runner.n_steps, self.rear_release_step + self.hold_steps)
            self.meter = CatchMeter(runner.model, self.grips, runner.free)
        elif i >= runner.window_step or (self.stepper.none_held and i > self.release_step):
            self.stepper.stop = i + 1  # the window closed without a catch, or it fell: a
            # legitimate miss whose indices are still measured

    # -- the chunked loop's side (`brachi.sim.chunks.ChunkSchedule`) ---------------------
    def horizon(self, i: int) -> int:
        """The first step after i where `controls` opens a grip or `after_step` stops the
        trial without a grip event; i + 1 while the catch is metered or nothing is held."""
        if (self.meter is not None and not self.meter.done) or self.stepper.none_held:
            return i + 1
        ends = [self.runner.n_steps]
        ends += [s for s in (self.release_step, self.rear_release_step) if s is not None and s > i]
        if self.catch_step is None:
            ends.append(self.runner.window_step + 1)
        return max(min(ends), i + 1)

    def block(self, a: int, b: int) -> np.ndarray:
        return self.desired[a:b] if self.catch_step is None else self.desired[self.catch_step]

    def cut(self, a: int, sensors: np.ndarray) -> int:
        return len(sensors)  # every step of a trial that acts is a horizon or a grip event

    def take(self, a: int, b: int, states: np.ndarray, sensors: np.ndarray) -> None:
        """`record` and `after_step` of steps a .. b - 1 with no grip event, from rollout's
        states and sensor data (row k - a: after and during step k)."""
        runner = self.runner
        if b - a > 1:
            before = sensors[:b - a - 1]  # what step k's record reads was computed in k - 1
            self.torque[a + 1:b] = before[:, runner.cols.force]
            if self.actual is not None:
                self.actual[a + 1:b] = states[:b - a - 1, runner.cols.qpos]
            at = runner.tracked_at
            ks = at[np.searchsorted(at, a + 1):np.searchsorted(at, b)]
            if ks.size:
                k, rows = self.k, before[ks - a - 1]
                self.sites[k:k + ks.size] = rows[:, runner.cols.site]
                self.com[k:k + ks.size] = rows[:, runner.cols.com]
                self.steps[k:k + ks.size] = ks
                self.k = k + ks.size
        np.maximum(self.speed, np.abs(states[:, runner.cols.qvel]).max(axis=0), out=self.speed)
        lo = max(a, self.release_step)
        if self.catch_step is not None or lo >= b:
            return
        self._nearest(sensors[lo - a:])
        if b - 1 >= runner.window_step:
            self.stepper.stop = b

    def _nearest(self, rows: np.ndarray) -> None:
        """after_step's approach update over these sensor rows: a squared distance the same
        to the bit as the loop's (its `**` is C pow), at the first row where it is least."""
        runner = self.runner
        bar_y, bar_z = runner.target_bar
        pos = rows[:, runner.cols.free_pos]
        dy, dz = pos[:, 1] - bar_y, pos[:, 2] - bar_z
        rough = dy * dy + dz * dz  # within an ulp or two of the loop's
        least = rough.min()
        for r in np.flatnonzero(rough <= least * (1 + NEAR_TIE)):
            gap = (pos[r, 1] - bar_y) ** 2 + (pos[r, 2] - bar_z) ** 2
            if gap < self.nearest:
                self.nearest = gap
                self.approach_speed = float(np.linalg.norm(rows[r, runner.cols.free_vel]))
                self.misaligned = math.acos(min(1.0, abs(float(rows[r, runner.cols.free_x]))))

    # -- a trial's first steps kept for the next (`brachi.sim.prefix`) ------------------
    def save_prefix(self) -> dict:
        """What this schedule recorded so far (paused before the release, nothing caught)."""
        k, i = self.k, self.release_step
        return {"k": k, "sites": self.sites[:k].copy(), "com": self.com[:k].copy(),
                "steps": self.steps[:k].copy(), "torque": self.torque[:i].copy(),
                "actual": None if self.actual is None else self.actual[:i].copy(),
                "speed": self.speed.copy(), "nearest": self.nearest}

    def load_prefix(self, saved: dict) -> None:
        k, i = saved["k"], self.release_step
        self.k = k
        self.sites[:k], self.com[:k], self.steps[:k] = saved["sites"], saved["com"], saved["steps"]
        self.torque[:i] = saved["torque"]
        if self.actual is not None:
            self.actual[:i] = saved["actual"]
        self.speed[:] = saved["speed"]
        self.nearest = saved["nearest"]

    def approach(self, result: TrialResult) -> None:
        """The approach and catch measures and peak joint speeds, into `result`."""
        nearest = self.nearest
        result.closest_approach = math.sqrt(nearest) if math.isfinite(nearest) else None
        result.approach_speed, result.approach_misalignment = (self.approach_speed,
                                                               self.misaligned)
        if self.meter is not None:
            result.catch_work, result.catch_peak_force = self.meter.work, self.meter.peak_force
        result.peak_joint_speed = {j: float(v) for j, v in
                                   zip(self.runner.joints, self.speed, strict=True)}
