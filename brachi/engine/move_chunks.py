"""Continuous locomotion's side of the chunked step loop (`brachi.sim.chunks.ChunkSchedule`):
how far a chunk may run, its set-points, where it is cut, and what `MoveSchedule` takes
from rollout's rows; and the approach to the bar reached for, step by step or over rows."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from brachi.engine.moves import Move
from brachi.engine.schedule import NEAR_TIE
from brachi.sim.chunks import low_passed

if TYPE_CHECKING:
    from brachi.engine.continuous import ContinuousRunner

__all__ = ["ChunkedMoves", "approach_at", "approach_over"]


class ChunkedMoves:
    """What `MoveSchedule` does for the chunked loop, over the state it keeps (a mixin: the
    attributes are MoveSchedule's)."""

    def horizon(self, i: int) -> int:
        """The first step after i where `controls` or `after_step` acts: the locomotion's
        start (move 0's release, the jaw armed), the step whose after_step finds a miss or
        lets the rear hand go (that step itself in Python); i + 1 while the catch is metered
        or nothing is held."""
        if (self.meter is not None and not self.meter.done) or self.stepper.none_held:
            return i + 1
        ends = [self.limit]
        start = self.start + self.locomotion_steps() - self.base
        if start > i:
            ends.append(start)
        acting = [self.rear_release - self.base - 1] if self.rear_release is not None else []
        if self.held is None:
            acting.append(self._miss_step(i))
        ends += [k if k > i else i + 1 for k in acting]
        return max(min(ends), i + 1)

    def locomotion_steps(self) -> int:
        """Steps from a move's start to where its locomotion starts (`controls`)."""
        runner = self.runner
        return max(0, int(round((runner.locomotion_start - self.tau0) / runner.dt))) + self.lead

    def _miss_step(self, i: int) -> int:
        """The first step from i whose after_step finds the bar missed, by the same sums."""
        runner = self.runner
        limit, dt = runner.tree.end + 0.1, runner.dt
        k = max(i, int((limit - self.tau0) / dt) + self.start + self.lead - self.base - 2)
        while not self.tau0 + (self.base + k - self.start - self.lead) * dt > limit:
            k += 1
        return k

    def block(self, a: int, b: int) -> np.ndarray:
        """`controls` of steps a .. b - 1, none of which opens a grip or changes the arming."""
        if self.held is not None:
            return self.held
        k = self.base + np.arange(a, b) - self.start - self.lead
        w = (np.clip(k / self.blend_steps, 0.0, 1.0) if self.move.index > 0
             else np.ones(len(k)))
        w = w * w * (3 - 2 * w)
        desired = self.desired[np.clip(k, 0, len(self.desired) - 1)]
        return (1 - w)[:, None] * self.blend_from + w[:, None] * desired

    def cut(self, a: int, sensors: np.ndarray) -> int:
        """The first row where the catching arm's sensor reads the body's load."""
        if not self._sensing():
            return len(sensors)
        over = np.flatnonzero(np.array(self._sensed(sensors)) > self.sense.threshold)
        return int(over[0]) if over.size else len(sensors)

    def take(self, a: int, b: int, states: np.ndarray, sensors: np.ndarray) -> None:
        """`record` and `controls` of steps a + 1 .. b - 1 and `after_step` of a .. b - 1,
        from rollout's states and sensor data (row k - a: after and during step k)."""
        runner = self.runner
        self.force[a:b] = sensors[:b - a, runner.cols.force]
        self.velocity[a:b] = states[:b - a, runner.cols.qvel]
        if b - a > 1:
            before = sensors[:b - a - 1]  # what step k reads before it was computed in k - 1
            self.sites[a + 1:b] = before[:, runner.move_cols.site]
            self.com[a + 1:b] = before[:, runner.cols.com]
            every = self.frame_every
            if every:
                for k in range(a + 1 + (-(a + 1)) % every, b, every):
                    self.frames.append(states[k - a - 1, runner.move_cols.qpos].copy())
            start = max(a + 1, self.start + self.locomotion_steps() - self.base)
            if self.held is None and start < b and \
                    self.state.holding[self.side] != self.move.to_bar:  # up to the catch only
                approach_over(runner, self.side, self.move, before[start - a - 1:])
        if self._sensing():
            self.sense.load = self._sensed(sensors[:b - a])[-1]

    def _sensing(self) -> bool:
        """Whether after_step reads the catching arm's sensor: the jaw closed on the bar."""
        return self.held is None and self.state.holding[self.side] == self.move.to_bar

    def _sensed(self, rows: np.ndarray) -> list[float]:
        """`LoadSense`'s low-passed load after each row, by its recurrence."""
        return low_passed(self.sense.load, self.sense.blend,
                          rows[:, self.runner.move_cols.wrist[self.side]])


def approach_at(runner: ContinuousRunner, data, side: str, move: Move) -> None:
    """Into `move`: the free grip site's least distance to the bar it reaches for so far, its
    speed and its axis's misalignment there, with this step's (a step before the jaw closes
    on that bar: at a catch, the speed it closed at)."""
    grips = runner.grips
    site = data.site_xpos[grips.site[side]]
    y, z = grips.bars[move.to_bar]
    gap = math.hypot(site[1] - y, site[2] - z)
    if move.closest_approach is None or gap < move.closest_approach:
        move.closest_approach = gap
        move.approach_speed = grips.speed(runner.model, data, side)
        move.approach_misalignment = grips.misalignment(data, side)


def approach_over(runner: ContinuousRunner, side: str, move: Move, rows: np.ndarray) -> None:
    """`approach_at` over these sensor rows: math.hypot's distance, recomputed where
    np.hypot's is within NEAR_TIE of the rows' least, the first least row kept."""
    y, z = runner.grips.bars[move.to_bar]
    pos = rows[:, runner.move_cols.grip[side]]
    rough = np.hypot(pos[:, 1] - y, pos[:, 2] - z)
    least = rough.min()
    for r in np.flatnonzero(rough <= least * (1 + NEAR_TIE)):
        gap = math.hypot(pos[r, 1] - y, pos[r, 2] - z)
        if move.closest_approach is None or gap < move.closest_approach:
            move.closest_approach = gap
            move.approach_speed = float(np.linalg.norm(rows[r, runner.move_cols.speed[side]]))
            move.approach_misalignment = math.acos(min(1.0, abs(float(
                rows[r, runner.move_cols.xaxis[side]]))))
