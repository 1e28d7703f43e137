"""The one-line Python entry: a scenario file compiled into a dm_control Composer environment.

    import brachi
    env = brachi.load("scenarios/overhand.yaml")
    timestep = env.reset()            # hanging from the start bar by both hands
    timestep = env.step(env.physics.data.ctrl.copy())   # 20 servo set-points, rad
    timestep.observation["gorilla_ii/joints_pos"]       # see env.observation_spec()

Also the compiled model's facts the CLI prints (`brachi model`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
from dm_control import composer, mjcf

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario
from brachi.config.checks import coefficient_problems
from brachi.config.validation import SET
from brachi.control import desired_trajectories, resolve_coefficients
from brachi.envs.episode import TrialTask
from brachi.envs.options import EnvOptions, env_options
from brachi.sim.task import PREFIX, Brachiation

__all__ = [
    "build_task",
    "checked_coefficients",
    "checked_overrides",
    "checked_scenario",
    "export_xml",
    "initial_posture",
    "load",
    "robot_mass",
    "standing_height",
]


def initial_posture(
    scenario: Scenario,
    tree: BehaviourTree,
    joints: Sequence[str],
    coefficients: Mapping[str, float] | None = None,
) -> dict[str, float]:
    """Joint -> desired angle (rad) at t = 0 s: where the servos hold the robot at reset.

    Coefficients are the scenario's initial values (1 where it names none), then
    ``coefficients``.
    """
    coeffs = resolve_coefficients(scenario, tree, coefficients)
    start = desired_trajectories(tree, joints, coeffs, np.array([0.0]))[0]
    return {j: float(a) for j, a in zip(joints, start, strict=True)}


def build_task(
    scenario: Scenario,
    tree: BehaviourTree,
    coefficients: Mapping[str, float] | None = None,
    options: EnvOptions | None = None,
) -> TrialTask:
    """The Composer task of ``scenario``, its servos set to the tree's posture at t = 0 s;
    options: the action mode and residual scale (`brachi.envs.options`)."""
    # The robot's actuator list gives the joint order without compiling the model.
    probe = Brachiation(scenario)
    joints = [_joint_name(a.joint) for a in probe.robot.actuators]
    options = options or EnvOptions(control_hz=None)
    return TrialTask(scenario, tree, initial_posture(scenario, tree, joints, coefficients),
                     residual=options.residual, residual_scale=options.residual_scale,
                     coefficients=dict(coefficients or {}))


def load(
    scenario_path: str | os.PathLike[str],
    overrides: Sequence[str] = (),
    *,
    coefficients: Mapping[str, float] | None = None,
    **options: object,
) -> composer.Environment:
    """A Composer environment of the scenario file, ``KEY=VALUE`` overrides applied: one trial
    whose set-points the agent gives, one physics step per action (`brachi.envs.episode`).

    Actions (``action_mode``): ``"setpoints"`` (the default), the 20 servo set-points (rad,
    actuator order, within the joint ranges); ``"residual"``, 20 offsets in [-1, 1], times
    ``residual_scale`` rad (default 0.2), added to the behaviour tree's set-points of that
    step. ``reset()`` hangs the robot from the start bar by both hands in the behaviour tree's
    posture at t = 0 s (with ``coefficients``, which also give the residual mode's
    set-points). The environment's random state is seeded with the scenario's ``seed``.

    Raises:
        brachi.config.ConfigError: the scenario or its behaviour file is invalid, an override
        is no ``KEY=VALUE`` text or sets what the scenario does not allow, a coefficient is
        none of the tree's or no value it may take, or an option is unknown or bad.
    """
    checked = env_options(options, control_hz=None, allowed=("action_mode", "residual_scale"))
    scenario, tree, _, coefficients = checked_scenario(scenario_path, overrides, coefficients)
    task = build_task(scenario, tree, coefficients, checked)
    # legacy_step=False: each step is one mj_step, as a trial steps
    return composer.Environment(task, random_state=scenario.seed, legacy_step=False,
                                strip_singleton_obs_buffer_dim=True)


def checked_scenario(path: str | os.PathLike[str], overrides: object, coefficients: object
                     ) -> tuple[Scenario, BehaviourTree, list[str], dict[str, float] | None]:
    """The scenario file (or shipped scenario) with `overrides`, its tree, the overrides and
    the coefficients, each checked as the command line checks them: a ConfigError at
    ``overrides:N:COL`` or ``coefficients: NAME`` for a bad one."""
    overrides = checked_overrides(overrides)
    try:
        scenario, tree = load_scenario(path, overrides)
    except ConfigError as err:  # an override's problem at its place in the list given
        raise ConfigError([replace(p, file="overrides") if p.file == SET else p
                           for p in err.problems]) from None
    return scenario, tree, overrides, checked_coefficients(coefficients, tree)


def checked_overrides(overrides: object) -> list[str]:
    """`overrides` as the list of ``KEY=VALUE`` texts it must be (a ConfigError at
    ``overrides:N:1`` otherwise: a lone string would be read letter by letter)."""
    if isinstance(overrides, str | bytes) or not isinstance(overrides, Sequence):
        raise ConfigError([Problem("overrides", 1, 1, "", "give a list of 'KEY=VALUE' texts "
                                   f"(as --set takes them), got {type(overrides).__name__}")])
    bad = [(i, o) for i, o in enumerate(overrides, start=1) if not isinstance(o, str)]
    if bad:
        raise ConfigError([Problem("overrides", i, 1, "", f"must be a 'KEY=VALUE' text, got "
                                   f"{o!r}") for i, o in bad])
    return list(overrides)


def checked_coefficients(coefficients: Mapping[str, float] | None,
                         tree: BehaviourTree) -> dict[str, float] | None:
    """`coefficients` checked as a learned.yaml's are: every name some behaviour's, every value
    a finite number, timing coefficients where Eq. 2 holds (a ConfigError at
    ``coefficients: NAME: ...`` naming each that is not)."""
    if coefficients is None:
        return None
    wrong = coefficient_problems(dict(coefficients) if isinstance(coefficients, Mapping)
                                 else coefficients, tree)
    if wrong:
        raise ConfigError([Problem("coefficients", 0, 0, name, message)
                           for name, message, _ in wrong])
    return {name: float(value) for name, value in coefficients.items()}


def export_xml(task: Brachiation, path: str | os.PathLike[str]) -> mujoco.MjModel:
    """Write the task's compiled MJCF (and any assets beside it) to ``path``; return the model
    MuJoCo loads back from that file, proving it stands alone."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    mjcf.export_with_assets(task.root_entity.mjcf_model, str(out.parent), out.name)
    return mujoco.MjModel.from_xml_path(str(out))


def _robot_bodies(model: mujoco.MjModel) -> np.ndarray:
    return np.array([model.body(i).name.startswith(PREFIX) for i in range(model.nbody)])


def robot_mass(model: mujoco.MjModel) -> float:
    """Total mass of the robot's bodies, kg (the ladder excluded)."""
    return float(model.body_mass[_robot_bodies(model)].sum())


def standing_height(model: mujoco.MjModel) -> float:
    """Height of the robot standing, m: lowest to highest point of its geoms with every joint
    at 0 rad except the shoulder pitches at pi (arms down by the sides; at 0 they point up)."""
    data = mujoco.MjData(model)
    for j in range(model.njnt):
        name = model.joint(j).name.removeprefix(PREFIX)
        if name.startswith("shoulder_pitch_"):
            data.qpos[model.jnt_qposadr[j]] = math.pi
    mujoco.mj_kinematics(model, data)
    mine = _robot_bodies(model)[model.geom_bodyid]
    # Vertical reach of each geom's local bounding box (centre, half sizes) in the world frame.
    aabb = model.geom_aabb[mine]
    rows = data.geom_xmat[mine].reshape(-1, 3, 3)[:, 2, :]  # world z of each local axis
    centre = data.geom_xpos[mine, 2] + np.einsum("gi,gi->g", rows, aabb[:, :3])
    reach = np.einsum("gi,gi->g", np.abs(rows), aabb[:, 3:])
    return float((centre + reach).max() - (centre - reach).min())


def _joint_name(joint: object) -> str:
    """An actuator's joint attribute (an MJCF element or its name) as a plain name."""
    return str(getattr(joint, "name", joint))
