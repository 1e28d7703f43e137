"""Passive pin grips that close only where a real gripper could.

Each hand's gripper is a jaw in front of its palm. The bar is *in the jaw* when its axis is
within `grip.reach` (at most 0.025 m) of the hand's grip site, in front of the palm (along
the hand's +z, the palm's outward normal), the hand's grip axis (its x) within
`grip.max_misalignment` of the bar's, and the hand moving slower than `grip.max_speed`
relative to the bar. The jaw's trigger closes it at the deepest point the bar reaches in the
jaw: the first physics step where the bar is in the jaw and no longer approaching the grip
site (a palm proximity switch: it fires when the bar stops going deeper, or seats).

The fingers close round the bar where it lies in the jaw: two connect constraints, anchored
in the hand at the two points of the bar's axis 2 x GRIP_HALF_WIDTH apart about the point
nearest the grip site, and in the world at the same points of the bar, make the closed grip a
passive pin whose axis is the bar's. Nothing is pulled into place: at the trigger the
constraints hold exactly, and they only stop the hand's remaining velocity relative to the
bar. A grip slips (opens) when its wrist force, low-passed over SLIP_TIME_CONSTANT, exceeds
`grip.hold_force`. `CatchMeter` reports what a catch does to the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from brachi.config.models import GripSpec, LadderSpec
from brachi.sim.robot import GRIP_HALF_WIDTH, PALM_DEPTH, SIDES

NO_BAR = -1
SLIP_TIME_CONSTANT = 0.02  # s
CATCH_LOAD_FRACTION = 1 / 3
CATCH_WINDOW = 0.1  # s from the jaw's trigger while the hand settles: catch work is counted


def bar_axes(ladder: LadderSpec) -> np.ndarray:
    """(count, 2): each bar axis's (y, z), m, in bar order."""
    return np.array(ladder.axes, dtype=float)


@dataclass
class GripState:
    """Which bar each hand holds (NO_BAR when open) and what happened, by side 'l'/'r'."""

    holding: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SIDES, NO_BAR))
    released: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SIDES, NO_BAR))
    load: dict[str, float] = field(default_factory=lambda: dict.fromkeys(SIDES, 0.0))
    events: list[tuple[float, str, str, int]] = field(default_factory=list)


class Grips:
    """The grip constraints and jaw checks of one compiled model."""

    def __init__(self, model: mujoco.MjModel, prefix: str, ladder: LadderSpec,
                 spec: GripSpec) -> None:
        self.ladder = ladder
        self.spec = spec
        self.eq = {s: [model.equality(f"grip_{s}_{k}").id for k in ("a", "b")] for s in SIDES}
        self.site = {s: model.site(f"{prefix}grip_{s}").id for s in SIDES}
        self.hand_body = {s: model.body(f"{prefix}hand_{s}").id for s in SIDES}
        self.force_adr = {
            s: model.sensor_adr[model.sensor(f"{prefix}wrist_force_{s}").id] for s in SIDES
        }
        self.bars = bar_axes(ladder)
        self.bar_y = self.bars[:, 0]
        self.min_alignment = math.cos(spec.max_misalignment)
        self.palm_clearance = ladder.radius - PALM_DEPTH  # least offset along the palm normal
        self._vel = np.zeros(6)

    # -- state changes -------------------------------------------------------------------
    def close(self, model: mujoco.MjModel, data: mujoco.MjData, state: GripState, side: str,
              bar: int) -> None:
        """Close `side`'s gripper round `bar` where the bar lies in its jaw."""
        sid = self.site[side]
        site, frame = data.site_xpos[sid], data.site_xmat[sid].reshape(3, 3)
        x = float(np.clip(site[0], -self.ladder.length / 2 + GRIP_HALF_WIDTH,
                          self.ladder.length / 2 - GRIP_HALF_WIDTH))
        centre = np.array([x, *self.bars[bar]])
        sense = math.copysign(1.0, frame[0, 0])  # the bar's direction nearest the grip axis
        body = self.hand_body[side]
        hand_pos, hand_rot = data.xpos[body], data.xmat[body].reshape(3, 3)
        for k, eq_id in enumerate(self.eq[side]):
            point = centre + (sense * (-GRIP_HALF_WIDTH, GRIP_HALF_WIDTH)[k], 0.0, 0.0)
            model.eq_data[eq_id, 0:3] = hand_rot.T @ (point - hand_pos)  # in the hand
            model.eq_data[eq_id, 3:6] = point  # in the world
            data.eq_active[eq_id] = 1
        state.holding[side] = bar
        state.released[side] = NO_BAR
        state.load[side] = 0.0
        state.events.append((float(data.time), "close", side, bar))

    def open(self, data: mujoco.MjData, state: GripState, side: str, why: str = "open") -> None:
        for eq_id in self.eq[side]:
            data.eq_active[eq_id] = 0
        state.released[side] = state.holding[side]
        state.events.append((float(data.time), why, side, state.holding[side]))
        state.holding[side] = NO_BAR

    # -- checks, cheap enough for every physics step ----------------------------------------
    def nearest_bar(self, point: np.ndarray) -> tuple[int, float]:
        """The bar whose axis is nearest `point` (world, m) and that distance (m)."""
        dist = np.hypot(self.bars[:, 0] - point[1], self.bars[:, 1] - point[2])
        bar = int(np.argmin(dist))
        return bar, float(dist[bar])

    def in_jaw(self, model: mujoco.MjModel, data: mujoco.MjData, state: GripState,
               side: str) -> int:
        """The bar `side`'s open jaw would close on now, or NO_BAR: the bar in the jaw (within
        reach, in front of the palm, square enough), the hand slow enough and no longer
        approaching it."""
        sid = self.site[side]
        p = data.site_xpos[sid]
        if abs(p[0]) > self.ladder.length / 2:
            return NO_BAR
        bar, dist = self.nearest_bar(p)
        if dist > self.spec.reach or bar == state.released[side]:
            return NO_BAR
        frame = data.site_xmat[sid].reshape(3, 3)
        offset = np.array([0.0, self.bars[bar, 0] - p[1], self.bars[bar, 1] - p[2]])
        if offset @ frame[:, 2] < self.palm_clearance:  # behind the palm
            return NO_BAR
        if abs(frame[0, 0]) < self.min_alignment:
            return NO_BAR
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, sid, self._vel, 0)
        velocity = self._vel[3:]
        if velocity @ velocity > self.spec.max_speed ** 2:
            return NO_BAR
        if offset @ velocity > 0:  # still going deeper into the jaw
            return NO_BAR
        return bar

    def speed(self, model: mujoco.MjModel, data: mujoco.MjData, side: str) -> float:
        """m/s: how fast `side`'s grip site moves (relative to the bars, which stand still)."""
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, self.site[side],
                                 self._vel, 0)
        return float(np.linalg.norm(self._vel[3:]))

    def misalignment(self, data: mujoco.MjData, side: str) -> float:
        """rad: the angle between `side`'s grip axis and the bars' axis (either sense)."""
        return math.acos(min(1.0, abs(float(data.site_xmat[self.site[side]][0]))))

    def catch_threshold(self, model: mujoco.MjModel) -> float:
        """N: a wrist load above this means the hand carries the body (a third of its weight);
        a free hand's own weight and reaching loads stay far below it."""
        root = model.body_rootid[self.hand_body["l"]]
        return CATCH_LOAD_FRACTION * float(model.body_subtreemass[root]) * 9.81

    def load(self, data: mujoco.MjData, side: str) -> float:
        """|force| (N) read by `side`'s wrist force sensor."""
        adr = self.force_adr[side]
        return float(np.linalg.norm(data.sensordata[adr:adr + 3]))


class CatchMeter:
    """What a catch does to the robot, from the jaw's trigger over CATCH_WINDOW: the work of
    the catching grip's constraint forces on the robot (J) and the largest raw wrist force
    (N). Call `step()` after each physics step inside the window."""

    def __init__(self, model: mujoco.MjModel, grips: Grips, side: str) -> None:
        self.eq_ids = np.array(grips.eq[side])
        self.adr = grips.force_adr[side]
        self.dt = model.opt.timestep
        self.steps_left = max(1, int(round(CATCH_WINDOW / self.dt)))
        self.work = 0.0
        self.peak_force = 0.0
        self._key: tuple[int, bytes] | None = None
        self._rows = np.zeros(0, dtype=int)

    def step(self, data: mujoco.MjData) -> None:
        # equality rows come first in the solver's rows, laid out by which equalities are on
        key = (data.ne, data.eq_active.tobytes())
        if key != self._key:
            ids = data.efc_id[:data.ne]
            mine = ids == self.eq_ids[0]
            for eq_id in self.eq_ids[1:]:  # np.isin's mask, without its cost (50 us a step)
                mine |= ids == eq_id
            self._key, self._rows = key, np.flatnonzero(mine)
        rows = self._rows
        # efc_vel = J qvel and qfrc = J' efc_force: power on the robot is their product
        self.work += float(data.efc_force[rows] @ data.efc_vel[rows]) * self.dt
        force = data.sensordata[self.adr:self.adr + 3]
        self.peak_force = max(self.peak_force, float(math.sqrt(force @ force)))
        self.steps_left -= 1

    @property
    def done(self) -> bool:
        return self.steps_left <= 0


def add_grip_constraints(arena_root, robot) -> None:
    """Add the (inactive) pin constraints of both hands to the arena's MJCF: each a connect
    between the hand and the world whose anchors `Grips.close` sets."""
    for side in SIDES:
        site = robot.grip_site(side)
        for k, offset in (("a", -GRIP_HALF_WIDTH), ("b", GRIP_HALF_WIDTH)):
            anchor = np.asarray(site.pos, float) + (offset, 0.0, 0.0)
            arena_root.equality.add("connect", name=f"grip_{side}_{k}", body1=robot.hand(side),
                                    anchor=anchor, active=False, solref=(0.01, 1.0))
