"""Passive pin grips: two connect constraints per hand along the bar axis.

A real gripper closes round the bar and then cannot put torque on it about the bar axis: two
point constraints 2 x GRIP_HALF_WIDTH apart along the bar leave exactly that one rotation
free. A grip closes only where a real gripper could: the grip site within `reach` of a bar's
axis (and on the bar), the hand moving slower than `max_speed`, its grip axis within
`max_misalignment` of the bar's. It slips (opens) when the wrist force sensor, low-passed
over the gripper's response time `SLIP_TIME_CONSTANT`, reads more than `hold_force`: friction
grips ride out millisecond impact spikes but not a sustained overload.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from brachi.config.models import GripSpec, LadderSpec
from brachi.sim.robot import GRIP_HALF_WIDTH, SIDES

NO_BAR = -1
SLIP_TIME_CONSTANT = 0.02  # s
CATCH_LOAD_FRACTION = 1 / 3


@dataclass
class GripState:
    """Which bar each hand holds (NO_BAR when open) and what happened, by side 'l'/'r'."""

    holding: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SIDES, NO_BAR))
    released: dict[str, int] = field(default_factory=lambda: dict.fromkeys(SIDES, NO_BAR))
    load: dict[str, float] = field(default_factory=lambda: dict.fromkeys(SIDES, 0.0))
    events: list[tuple[float, str, str, int]] = field(default_factory=list)


class Grips:
    """Index bookkeeping for the grip constraints of one compiled model."""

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
        self.bar_y = np.arange(ladder.count) * ladder.spacing
        self._vel = np.zeros(6)

    # -- state changes -------------------------------------------------------------------
    def close(self, model: mujoco.MjModel, data: mujoco.MjData, state: GripState, side: str,
              bar: int) -> None:
        """Close `side`'s gripper on `bar`: anchors on the bar axis at the hand's x."""
        centre = data.site_xpos[self.site[side]]
        x = float(np.clip(centre[0], -self.ladder.length / 2 + GRIP_HALF_WIDTH,
                          self.ladder.length / 2 - GRIP_HALF_WIDTH))
        for k, eq_id in enumerate(self.eq[side]):
            offset = (-GRIP_HALF_WIDTH, GRIP_HALF_WIDTH)[k]
            model.eq_data[eq_id, 3:6] = (x + offset, self.bar_y[bar], self.ladder.height)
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
    def reachable_bar(self, model: mujoco.MjModel, data: mujoco.MjData, state: GripState,
                      side: str) -> int:
        """The bar `side`'s open gripper could close on now, or NO_BAR."""
        p = data.site_xpos[self.site[side]]
        dz = p[2] - self.ladder.height
        if abs(dz) > self.spec.reach or abs(p[0]) > self.ladder.length / 2:
            return NO_BAR
        bar = int(np.argmin(np.abs(self.bar_y - p[1])))
        if bar == state.released[side] or (p[1] - self.bar_y[bar]) ** 2 + dz**2 > \
                self.spec.reach**2:
            return NO_BAR
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, self.site[side],
                                 self._vel, 0)
        if np.linalg.norm(self._vel[3:]) > self.spec.max_speed:
            return NO_BAR
        grip_axis = data.site_xmat[self.site[side]].reshape(3, 3)[:, 0]
        if np.arccos(min(1.0, abs(grip_axis[0]))) > self.spec.max_misalignment:
            return NO_BAR
        return bar

    def catch_threshold(self, model: mujoco.MjModel) -> float:
        """N: a wrist load above this means the hand carries the body (a third of its weight);
        a free hand's own weight and reaching loads stay far below it."""
        root = model.body_rootid[self.hand_body["l"]]
        return CATCH_LOAD_FRACTION * float(model.body_subtreemass[root]) * 9.81

    def load(self, data: mujoco.MjData, side: str) -> float:
        """|force| (N) read by `side`'s wrist force sensor."""
        adr = self.force_adr[side]
        return float(np.linalg.norm(data.sensordata[adr:adr + 3]))


def add_grip_constraints(arena_root, robot) -> None:
    """Add the (inactive) pin constraints of both hands to the arena's MJCF."""
    for side in SIDES:
        site = robot.grip_site(side)
        for k, offset in (("a", -GRIP_HALF_WIDTH), ("b", GRIP_HALF_WIDTH)):
            anchor = np.asarray(site.pos, float) + (offset, 0.0, 0.0)
            arena_root.equality.add("connect", name=f"grip_{side}_{k}", body1=robot.hand(side),
                                    anchor=anchor, active=False, solref=(0.01, 1.0))
