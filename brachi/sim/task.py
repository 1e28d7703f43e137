"""The brachiation task: robot and ladder joined by a Composer task."""

from __future__ import annotations

import math

import mujoco
import numpy as np
from dm_control import composer

from brachi.config.models import Scenario
from brachi.sim.grip import NO_BAR, SLIP_TIME_CONSTANT, Grips, GripState, add_grip_constraints
from brachi.sim.ladder import Ladder
from brachi.sim.robot import HAND_OF, SIDES, GorillaII
from brachi.sim.sensors import add_engine_sensors

PREFIX = "gorilla_ii/"


class Brachiation(composer.Task):
    """Hang from the start bar with both hands; the free hand catches the target bar.

    Actions are the 20 servo set-points (rad, actuator order). Grips close by themselves where
    a real gripper could (see `brachi.sim.grip`); `release(physics, side)` opens one.
    """

    def __init__(self, scenario: Scenario, posture: dict[str, float] | None = None) -> None:
        self._scenario = scenario
        self._robot = GorillaII(mass_scale=scenario.robot.mass_scale)
        self._arena = Ladder(scenario.ladder)
        self._arena.mjcf_model.option.timestep = scenario.trial.timestep
        self._arena.add_free_entity(self._robot)
        self._robot.observables.enable_all()
        add_grip_constraints(self._arena.mjcf_model, self._robot)
        add_engine_sensors(self._arena.mjcf_model, self._robot)
        self._posture = dict(posture or {})
        self.set_timesteps(control_timestep=scenario.trial.timestep,
                           physics_timestep=scenario.trial.timestep)
        self.grip_state = GripState()
        self._grips: Grips | None = None

    # -- composer.Task -------------------------------------------------------------------
    @property
    def root_entity(self) -> Ladder:
        return self._arena

    @property
    def robot(self) -> GorillaII:
        return self._robot

    @property
    def scenario(self) -> Scenario:
        return self._scenario

    def grips(self, physics) -> Grips:
        if self._grips is None:
            self._grips = Grips(physics.model.ptr, PREFIX, self._scenario.ladder,
                                self._scenario.grip)
        return self._grips

    def initialize_episode(self, physics, random_state) -> None:
        self.grip_state = hang(physics.model.ptr, physics.data.ptr, self.grips(physics),
                               self._scenario, self._posture)
        self._check = GripCheck(physics.model.ptr, physics.data.ptr, self.grips(physics),
                                self.grip_state)

    def before_step(self, physics, action, random_state) -> None:
        physics.set_control(action)

    def after_step(self, physics, random_state) -> None:
        self._check()

    def get_reward(self, physics) -> float:
        return 0.0

    def should_terminate_episode(self, physics) -> bool:
        return all(b == NO_BAR for b in self.grip_state.holding.values())

    def release(self, physics, side: str) -> None:
        """Open the gripper of `side` ('left'/'right' or 'l'/'r')."""
        self.grips(physics).open(physics.data.ptr, self.grip_state, HAND_OF.get(side, side))
        self._check.changed()


def actuated_joints(model: mujoco.MjModel) -> list[str]:
    """Joint names (without prefix) in actuator order."""
    return [model.joint(model.actuator_trnid[i, 0]).name.removeprefix(PREFIX)
            for i in range(model.nu)]


def hang(model: mujoco.MjModel, data: mujoco.MjData, grips: Grips, scenario: Scenario,
         posture: dict[str, float]) -> GripState:
    """Reset to hanging from the start bar by both hands, at rest, servos at `posture`."""
    mujoco.mj_resetData(model, data)
    for i, name in enumerate(actuated_joints(model)):
        angle = posture.get(name, 0.0)
        data.qpos[model.jnt_qposadr[model.actuator_trnid[i, 0]]] = angle
        data.ctrl[i] = angle
    mujoco.mj_kinematics(model, data)
    grip_mid = 0.5 * (data.site_xpos[grips.site["l"]] + data.site_xpos[grips.site["r"]])
    bar = scenario.ladder.start
    target = np.array([0.0, *scenario.ladder.axes[bar]])
    root = model.jnt_qposadr[int(np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)[0])]
    data.qpos[root:root + 3] += target - grip_mid
    mujoco.mj_forward(model, data)
    state = GripState()
    for side in SIDES:
        grips.close(model, data, state, side, bar)
    state.events.clear()
    mujoco.mj_forward(model, data)
    return state


class GripCheck:
    """Close open jaws on a bar in them, open grips that slip: run after every physics step.

    armed: side -> the one bar its controller lets it close on (a side not in it stays open);
    None lets either open gripper close on any bar but the one it let go of. The wrist force
    sensors are read through views made once, so a held hand's check costs a few arithmetic
    operations. Call `changed()` after opening or closing a grip outside the check.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, grips: Grips,
                 state: GripState, armed: dict[str, int] | None = None) -> None:
        self.model, self.data, self.grips, self.state = model, data, grips, state
        self.armed = armed
        self.blend = min(1.0, model.opt.timestep / SLIP_TIME_CONSTANT)
        self.limit = grips.spec.hold_force
        self.sides = [(s, data.sensordata[grips.force_adr[s]:grips.force_adr[s] + 3])
                      for s in SIDES]
        self.none_held = False
        self.changed()

    def changed(self) -> None:
        self.none_held = all(b == NO_BAR for b in self.state.holding.values())

    def __call__(self) -> str | None:
        """One check; 'l'/'r' when that hand's jaw triggered (a catch)."""
        state, armed = self.state, self.armed
        holding, load, blend = state.holding, state.load, self.blend
        caught = None
        moved = False
        for side, force in self.sides:
            if holding[side] == NO_BAR:
                if armed is not None and side not in armed:
                    continue
                bar = self.grips.in_jaw(self.model, self.data, state, side)
                if bar != NO_BAR and (armed is None or armed[side] == bar):
                    self.grips.close(self.model, self.data, state, side, bar)
                    caught, moved = side, True
            else:
                value = load[side]
                value += blend * (math.sqrt(force.dot(force)) - value)
                load[side] = value
                if value > self.limit:
                    self.grips.open(self.data, state, side, why="slip")
                    moved = True
        if moved:
            self.changed()
        return caught


def update_grips(model: mujoco.MjModel, data: mujoco.MjData, grips: Grips,
                 state: GripState, armed: dict[str, int] | None = None) -> str | None:
    """One `GripCheck` on its own (for callers that do not keep one across steps)."""
    return GripCheck(model, data, grips, state, armed)()
