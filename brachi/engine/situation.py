"""The situation a move starts from, measured as the robot would measure it: where the bar it
reaches for is (gap, rise), which hand reaches, and the state of its swing.

The swing's state is read from the robot's own sensors at the move's start: the centre of
gravity and its velocity from the tracker's markers (the paper's estimate from marker
positions, `brachi.measure.tracking.CogModel`; its velocity as the tracker's markers move,
the estimate's change over one millisecond of their velocities), relative to the bar the
support hand holds; and the legs' hip pitch and its rate from the joint encoders (both legs'
mean). All in the first move's frame: a right-handed move is the left-handed one mirrored
across x = 0, which leaves y, z and the legs' mean as they are.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import mujoco
import numpy as np

from brachi.engine.continuous import STATE, ContinuousRunner
from brachi.sim.task import PREFIX

__all__ = ["FEATURES", "Situation", "move_situation", "state_features"]

H = 1e-3  # s: the step over which the estimate's velocity is taken

FEATURES: dict[str, float] = {
    "gap": 0.04,        # m along the ladder to the bar reached for
    "rise": 0.03,       # m up to it
    "cog_y": 0.05,      # m: the centre of gravity (tracker estimate) from the support bar, along y
    "cog_z": 0.05,      # m: ... and up (negative: below)
    "cog_vy": 0.15,     # m/s: its velocity (tracker)
    "cog_vz": 0.15,     # m/s
    "hip": 0.2,         # rad: the legs' hip pitch (joint encoders, both legs' mean)
    "hip_v": 1.0,       # rad/s: its velocity
}
"""Feature name -> the scale (its unit's worth of "different") that the skill model's
distances and length scales are measured in."""


@dataclass(frozen=True)
class Situation:
    """What a move starts from: the bar it reaches for (gap, rise: m), the hand, and the
    robot's state (`state`: FEATURES' other names -> value; none from rest), in the first
    move's frame."""

    gap: float
    rise: float
    hand: str
    state: Mapping[str, float] = field(default_factory=dict)

    def vector(self) -> np.ndarray:
        """The features in FEATURES' order, each over its scale (0 for one not measured)."""
        values = {"gap": self.gap, "rise": self.rise, **self.state}
        return np.array([float(values.get(name, 0.0)) / scale
                         for name, scale in FEATURES.items()])

    def record(self) -> dict[str, object]:
        return {"gap": self.gap, "rise": self.rise, "hand": self.hand, "state": dict(self.state)}


def state_features(runner: ContinuousRunner, state: np.ndarray, side: str,
                   support_bar: tuple[float, float]) -> dict[str, float]:
    """The swing's state at the integration state `state` (mjSTATE_INTEGRATION) of the
    runner's model, for a move by hand `side` ('l'/'r') with the other holding the bar at
    `support_bar` (y, z: m): cog_y, cog_z (m), cog_vy, cog_vz (m/s), hip (rad), hip_v
    (rad/s)."""
    model = runner.model
    data = runner.scratch()
    mujoco.mj_setState(model, data, state, STATE)
    mujoco.mj_forward(model, data)
    cog = runner.cog if side == runner.free else runner.cog_mirror
    velocity = np.zeros(6)
    points, moved = {}, {}
    for name in cog.markers:
        site = runner.all_sites[name]
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, velocity, 0)
        points[name] = data.site_xpos[site].copy()
        moved[name] = points[name] + H * velocity[3:]
    at, later = cog.estimate(points), cog.estimate(moved)
    hips = [model.joint(f"{PREFIX}hip_pitch_{s}") for s in ("l", "r")]
    return {"cog_y": float(at[1] - support_bar[0]), "cog_z": float(at[2] - support_bar[1]),
            "cog_vy": float((later[1] - at[1]) / H), "cog_vz": float((later[2] - at[2]) / H),
            "hip": float(np.mean([data.qpos[j.qposadr[0]] for j in hips])),
            "hip_v": float(np.mean([data.qvel[j.dofadr[0]] for j in hips]))}


def move_situation(runner: ContinuousRunner, bar: int, side: str,
                   state: np.ndarray | None) -> Situation:
    """The situation of the move from bar `bar` to the next by hand `side`, its start at
    `state` (None: from rest, hanging still: no swing state)."""
    ladder = runner.scenario.ladder
    gap, rise = ladder.gap(bar + 1), ladder.rise(bar + 1)
    hand = {"l": "left", "r": "right"}[side]
    if state is None:
        return Situation(gap, rise, hand)
    features = state_features(runner, state, side, tuple(runner.grips.bars[bar]))
    return Situation(gap, rise, hand, features)

