"""Continuous locomotion's side of the step loop (`MoveSchedule`): move after move."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from brachi.engine.mirror import OTHER
from brachi.engine.move_chunks import ChunkedMoves, approach_at
from brachi.engine.moves import Move, MoveStart
from brachi.sim.grip import NO_BAR, CatchMeter
from brachi.sim.stepper import LoadSense, Stepper

if TYPE_CHECKING:
    from brachi.engine.continuous import ContinuousRunner

__all__ = ["MoveSchedule"]


class MoveSchedule(ChunkedMoves):
    """Continuous locomotion's side of the step loop: which set-points each step takes (the
    move's table, blended from the frozen ones; frozen from the sensed catch on), when each
    hand lets go, when a move starts, misses or the run ends. Steps are counted from the run
    at rest (`base` + the loop's step), so a run from a `MoveStart` times everything as the
    run it came from.

    `continuous.gait` says where a later move starts. hang: at the rear hand's release,
    `continuous.release_delay` after the sensed catch (the robot hangs from both bars
    meanwhile). swing: at the sensed catch itself; the move holds the frozen set-points
    for its `lead` (release_delay times its `continuous.release_timing` coefficient), then
    lets go with its free hand, the rear one, and plays its table: a later move runs from
    catch to catch, and its trials (from a `MoveStart` taken at the catch) learn when it
    lets go."""

    def __init__(self, runner: ContinuousRunner, stepper: Stepper, moves: int,
                 coeffs: list[dict[str, float]], frame_rate: float, base: int = 0) -> None:
        scenario, dt = runner.scenario, runner.dt
        self.runner, self.stepper, self.moves, self.base = runner, stepper, moves, base
        self.data, self.state, self.coeffs = runner.data, stepper.state, coeffs
        self.chosen: list[dict[str, float]] = []  # each later move's coefficients, as begun
        self.sense = LoadSense(runner.model, runner.grips)
        spec = scenario.continuous
        self.swing, self.release_timing = spec.gait == "swing", spec.release_timing
        self.delay = scenario.grip.release_delay if spec.release_delay is None \
            else spec.release_delay
        self.delay_steps = int(round(self.delay / dt))
        self.lead = 0  # steps the move's frozen set-points hold before its table starts
        self.meter: CatchMeter | None = None
        self.meter_move: Move | None = None  # the move whose catch the meter measures
        self.hold_steps = int(round(scenario.trial.hold / dt))
        self.blend_steps = max(1, int(round(runner.blend / dt)))
        self.log: list[Move] = []
        self.starts: list[MoveStart] = []
        self.held: np.ndarray | None = None
        self.rear_release: int | None = None
        self.fell, self.reason = False, ""
        self.ids = list(runner.all_sites.values())
        longest = self.delay * (scenario.learning.bounds[1] if self.release_timing else 1.0)
        per_move = runner.tree.end - runner.secondary_from + max(self.delay_steps * dt,
                                                                 longest) + 0.5
        self.limit = int(math.ceil(((runner.tree.end if base == 0 else 0.0)
                                    + moves * per_move + 1.0) / dt))
        self.sites = np.empty((self.limit + 1, len(self.ids), 3))
        self.com = np.empty((self.limit + 1, 3))
        # each step's actuator forces and the actuated joints' velocities after it: what the
        # servos' work and speeds are metered from (`ContinuousRunner.meter`)
        nu = runner.model.nu
        self.force = np.zeros((self.limit + 1, nu))
        self.velocity = np.zeros((self.limit + 1, nu))
        self.qvel, self.dof = self.data.qvel, runner.dof_index
        self.frame_every = int(round(1.0 / (frame_rate * dt))) if frame_rate > 0 else 0
        self.frames: list[np.ndarray] = []

    def begin_first(self, desired: np.ndarray) -> None:
        """Move 0: the behaviour tree from t = 0, as a trial runs it."""
        runner = self.runner
        self.move = Move(0, runner.free, runner.scenario.ladder.start,
                         runner.scenario.ladder.start + 1, release_time=runner.locomotion_start,
                         locomotion_time=runner.locomotion_start)
        self.log.append(self.move)
        self.side, self.tau0, self.desired, self.start = runner.free, 0.0, desired, 0
        self.blend_from = desired[0].copy()
        self.meter, self.lead = None, 0

    def begin(self, index: int, side: str, from_bar: int, step: int, t: float,
              held: np.ndarray) -> None:
        """Move `index` from step `step` (s `t`): the secondary swing, blended from `held`
        (swing gait: after `held` for the move's lead, when its free hand lets go)."""
        runner = self.runner
        self.side, self.tau0 = side, runner.secondary_from
        values = self.coeffs[min(len(self.log), len(self.coeffs) - 1)]
        if runner.choose is not None:  # chosen now, from what the robot measures here
            values = runner.coefficients(values, runner.choose(index, side, from_bar))
        self.chosen.append(values)
        self.desired = runner.move_desired(values, self.tau0, side)
        self.start, self.blend_from, self.held = step, held, None
        self.sense.reset()
        if self.meter is not None and self.meter.done:
            self.meter = None
        self.lead = self.delay_steps_of(values) if self.swing else 0
        release = t if not self.lead else (step + self.lead) * runner.dt
        locomotion = release + runner.locomotion_start - self.tau0 \
            if runner.locomotion_start >= self.tau0 else release  # (no secondary swing)
        self.move = Move(index, side, from_bar, from_bar + 1, release_time=release,
                         locomotion_time=locomotion)
        self.log.append(self.move)

    def delay_steps_of(self, values: dict[str, float]) -> int:
        """Steps from a sensed catch to the rear hand's release for a move with these
        coefficients: release_delay, times its release_timing coefficient (swing gait)."""
        if self.release_timing is None:
            return self.delay_steps
        return int(round(self.delay * values[self.release_timing] / self.runner.dt))

    def record(self, i: int) -> None:
        data = self.data
        self.sites[i] = data.site_xpos[self.ids]
        self.com[i] = data.subtree_com[self.runner.torso]
        if self.frame_every and i % self.frame_every == 0:
            self.frames.append(data.qpos.copy())

    def controls(self, i: int) -> np.ndarray:
        runner, move, side = self.runner, self.move, self.side
        k = self.base + i - self.start - self.lead  # steps into this move's set-point table
        locomotion = k >= max(0, int(round((runner.locomotion_start - self.tau0) / runner.dt)))
        if locomotion and self.state.holding[side] not in (NO_BAR, move.to_bar):
            self.stepper.open(side)  # the free hand lets go (move 0's, or the swing gait's)
        self.stepper.check.armed = {side: move.to_bar} if locomotion and self.held is None \
            else {}
        if self.held is not None:
            return self.held
        if locomotion and self.state.holding[side] != move.to_bar:  # up to the catch only
            approach_at(runner, self.data, side, move)
        w = max(0.0, min(1.0, k / self.blend_steps)) if move.index > 0 else 1.0
        w = w * w * (3 - 2 * w)  # smoothstep from the held set-points
        desired = self.desired
        return (1 - w) * self.blend_from + w * desired[min(max(k, 0), len(desired) - 1)]

    def after_step(self, i: int, caught: str | None) -> None:
        runner, move, side, stepper = self.runner, self.move, self.side, self.stepper
        self.force[i] = self.data.actuator_force
        self.velocity[i] = self.qvel[self.dof]
        a = self.base + i  # the step since the run began at rest
        t = (a + 1) * runner.dt
        if caught == side and (self.meter is None or self.meter.done):  # the jaw closed
            self.meter, self.meter_move = CatchMeter(runner.model, runner.grips, side), move
        elif self.meter is not None and not self.meter.done:
            self.meter.step(self.data)  # (in the swing gait, maybe into the next move)
            self.meter_move.catch_work = self.meter.work
            self.meter_move.catch_peak_force = self.meter.peak_force
        if self.held is None and self.state.holding[side] == move.to_bar and \
                self.sense(self.data, side):  # the catching arm's sensor: it carries the body
            move.catch_time, move.caught, move.catch_step = t, True, a + 1
            self.held = self.data.ctrl.copy()
            if move.index == 0:
                runner.lanes[side] = float(self.data.site_xpos[runner.all_sites[
                    f"hand_{side}"]][0])
            if self.swing:
                self._catch_to_catch(i, t)
            else:
                self.rear_release = a + 1 + self.delay_steps
        if stepper.none_held:
            self.fell, self.reason, stepper.stop = True, f"fell at t={t:.2f} s", i + 1
        elif self.held is None and \
                self.tau0 + (a - self.start - self.lead) * runner.dt > runner.tree.end + 0.1:
            self.reason = f"move {move.index} missed bar {move.to_bar}"
            stepper.stop = i + 1
        elif a + 1 == self.rear_release:
            self._next_move(i, t)

    # -- the chunked loop's side (`brachi.sim.chunks.ChunkSchedule`) ---------------------
    def _catch_to_catch(self, i: int, t: float) -> None:
        """Swing gait, at a sensed catch: the next move's start is kept, and the next move
        starts here (its free hand, the rear one, lets go after its lead); after the last
        move the rear hand lets go release_delay (times this move's release_timing
        coefficient) later, and the run hangs on a hold and ends."""
        runner, move = self.runner, self.move
        a = self.base + i + 1
        start = runner.snapshot(self.state, move.index + 1, OTHER[self.side], move.to_bar, a,
                                t, self.held)
        start.since = move.catch_time  # (nothing metered since the catch yet)
        start.work, start.peak = runner.metered(self, a - self.base, a - self.base)
        self.starts.append(start)
        if len(self.log) == self.moves:
            values = self.chosen[-1] if self.chosen else self.coeffs[
                min(len(self.log) - 1, len(self.coeffs) - 1)]
            self.rear_release = a + self.delay_steps_of(values)
            return
        self.begin(move.index + 1, OTHER[self.side], move.to_bar, a, t, self.held)

    def _next_move(self, i: int, t: float) -> None:
        """The rear hand lets go; the next move starts, or the run hangs on a hold and ends.
        Either way the next move's start is kept (swing gait: the run's last hold, its start
        kept at the catch)."""
        runner, move, stepper = self.runner, self.move, self.stepper
        self.rear_release = None
        other = OTHER[self.side]
        if self.state.holding[other] != NO_BAR:
            stepper.open(other)
        if self.swing:
            stepper.stop, self.reason = i + 1 + self.hold_steps, f"{self.moves} moves done"
            return
        a = self.base + i + 1
        start = runner.snapshot(self.state, move.index + 1, other, move.to_bar, a, t,
                                self.held)
        # the servos' work and speeds since this move's catch, carried to the next move
        lo = move.catch_step - self.base
        start.since = move.catch_time
        start.work, start.peak = runner.metered(self, lo, i + 1)
        self.starts.append(start)
        if len(self.log) == self.moves:  # hang on from the last bar to show it holds
            stepper.stop, self.reason = i + 1 + self.hold_steps, f"{self.moves} moves done"
            return
        self.begin(move.index + 1, other, move.to_bar, a, t, self.held)
