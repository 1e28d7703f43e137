"""The environments' reward: four bounded terms, the same in both step loops (`Reward`).

Each physics step earns (an action earns the sum over its physics steps):

- approach, in [0, 1] over an episode: how much nearer the free hand's grip site came to the
  target bar's axis (yz) than it ever was since its release, over the gap between the start
  and the target bar: (min(closest before, gap) - min(closest now, gap)) / gap, with closest
  the trial's `closest_approach` so far (up to the catch). It sums to 1 - closest / gap: the
  paper's first index (d_hand) as a dense signal, never negative, so swinging back after a
  miss costs nothing and a policy cannot earn it twice.
- catch, 1 once: at the physics step where the free hand's jaw closes on the target bar (the
  event the task is about, rare for a policy that starts far from it: a bonus makes it
  stand out above the shaping).
- effort, in [-EFFORT * T, 0] over an episode of T s: -EFFORT * dt * the mean over the 20
  servos of (torque / its limit)^2. The servos are torque-limited and the paper's motion
  is a smooth one; without it a policy may chatter between saturated set-points at no cost.
  It is small (the untuned motion spends 0.012 in its 7 s, random set-points about 0.4): it
  breaks ties, it does not rule.

and the episode's last step earns, from the judged trial (`brachi trial`'s own numbers):

- held, 1: the catch held (`trial.hold` s on the target bar alone), and
- tolerance, in [0, 1], only with a held catch: the fraction of the scenario's performance
  indices within their tolerance. A held catch with every index within tolerance is the
  scenario's success (`catch_and_tolerance`): it alone brings an episode to 3, and the
  fraction gives a signal for each index brought into tolerance.

So an episode's return lies in [-EFFORT * T, 4]: bounded, whatever the actions. A fall or a
divergence earns nothing more: it ends the episode, which loses the bonuses to come.
"""

from __future__ import annotations

import math

import numpy as np

from brachi.engine.result import TrialResult
from brachi.engine.trial import TrialRunner
from brachi.sim.grip import GripState

__all__ = ["EFFORT", "Reward"]

EFFORT = 0.1  # per s with every servo at its torque limit


class Reward:
    """The reward terms of one runner's episodes (see the module's docstring)."""

    def __init__(self, runner: TrialRunner) -> None:
        ladder = runner.scenario.ladder
        start, target = ladder.axes[ladder.start], ladder.axes[ladder.target]
        self.gap = math.hypot(target[0] - start[0], target[1] - start[1])
        self.inverse_limit = 1.0 / np.abs(runner.model.actuator_forcerange).max(axis=1)
        self.dt = runner.dt
        self.free, self.target = runner.free, ladder.target
        self.reset()

    def reset(self) -> None:
        self.potential = 1.0  # min(closest, gap) / gap
        self.caught = False
        self._seen = 0  # grip events looked at

    def step(self, nearest: float, state: GripState, forces: np.ndarray) -> float:
        """approach + catch + effort of physics steps whose actuator forces (N m) are the
        rows of `forces` (or one row), `nearest` (m^2) the trial's squared closest approach
        after them (inf before the release)."""
        now = min(math.sqrt(nearest), self.gap) / self.gap if math.isfinite(nearest) else 1.0
        reward, self.potential = self.potential - now, now
        events = state.events
        if not self.caught and len(events) > self._seen:
            self.caught = any(kind == "close" and side == self.free and bar == self.target
                              for _, kind, side, bar in events[self._seen:])
            self._seen = len(events)
            reward += float(self.caught)
        return reward + self.effort(forces)

    def effort(self, forces: np.ndarray) -> float:
        """-EFFORT * dt * sum over the rows (physics steps) of mean((force / limit)^2); a row
        that is not finite (a divergence) counts as every servo at its limit."""
        scaled = (forces * self.inverse_limit).ravel()
        load = float(scaled @ scaled) / self.inverse_limit.size
        if not math.isfinite(load):
            load = scaled.size / self.inverse_limit.size
        return -EFFORT * self.dt * load

    @staticmethod
    def end(result: TrialResult) -> float:
        """held + tolerance of the judged episode."""
        if not result.held:
            return 0.0
        within = result.within_tolerance
        return 1.0 + sum(bool(v) for v in within.values()) / max(1, len(within))
