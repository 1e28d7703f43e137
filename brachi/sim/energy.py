"""What the servos spend: their mechanical work, metered from the step loop's records.

A servo is voltage-driven (`brachi/assets/gorilla_ii/README.md`): MuJoCo's actuator force
(N m, the PD law clipped at the stall torque) is its command, and the motor's back-EMF and
the gear's viscous friction are the joint's damping (`dof_damping`, N m s/rad). The torque the
servo puts on its joint is the actuator force less the damping times the joint's velocity,
and its mechanical power that torque times the velocity. In physics step k the actuator
force is computed from the state before the step and the velocity taken is the one after it:
with the semi-implicit update of the hinge angles (`qpos += dt * qvel` after the velocity
update) force times that velocity times dt is the force times the step's angle change, and
the implicit integrators' damping acts on that same new velocity. The *positive* work (J)
sums, joint by joint, only the steps where a servo drives its joint (power > 0): a servo
that brakes gives nothing back, as a geared motor without regeneration does not. `balance`
sets the actuators' work, the damping's and dry friction's losses and the other constraint
rows' work against MuJoCo's own energy (`mjENBL_ENERGY`).

Sums here are sequential, step after step (`running_sum`), so a sum split at any step and
carried on gives the same float as one taken at once: a move run from a saved start
(`brachi.engine.moves.MoveStart`) meters what the run it came from metered, to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["EnergyTerms", "balance", "positive_power", "robot_mass", "running_sum"]


def positive_power(force: np.ndarray, velocity: np.ndarray, damping: np.ndarray) -> np.ndarray:
    """W per step: the sum over servos of max(0, (force - damping x velocity) x velocity);
    rows are steps, columns servos (N m, rad/s, N m s/rad). Summed column after column, so
    each row's value does not depend on how many rows there are."""
    power = np.maximum((force - damping * velocity) * velocity, 0.0)
    total = np.zeros(len(power))
    for j in range(power.shape[1]):
        total += power[:, j]
    return total


def running_sum(start: float, values: np.ndarray) -> float:
    """start + values[0] + values[1] + ..., added in that order (not numpy's pairwise sum)."""
    total = float(start)
    for value in np.asarray(values, dtype=float).tolist():
        total += value
    return total


def robot_mass(model: mujoco.MjModel, body: int) -> float:
    """kg: the whole robot's mass, the subtree of `body`'s root."""
    return float(model.body_subtreemass[model.body_rootid[body]])


@dataclass
class EnergyTerms:
    """J over a stretch of steps (see `balance`)."""

    actuators: float  # the actuator forces' work on their joints (either sign)
    positive: float  # the servos' positive work: `positive_power` summed over the steps
    damping: float  # the loss to joint damping (the servos' back-EMF): >= 0
    friction: float  # the loss to dry joint friction (`frictionloss` rows): >= 0
    constraints: float  # the work of every other constraint row (the grips' pins, contacts)
    change: float  # MuJoCo's energy, potential + kinetic, after the stretch minus before

    @property
    def residual(self) -> float:
        """What the terms leave unexplained: the change minus the work of every force."""
        return self.change - (self.actuators - self.damping - self.friction + self.constraints)


def balance(model: mujoco.MjModel, data: mujoco.MjData, steps: int,
            controls: np.ndarray | None = None) -> EnergyTerms:
    """Step `steps` times with `mj_step` (set-points `controls[k]` at step k, else as they
    are) and account for MuJoCo's energy (`data.energy`, potential + kinetic, with
    `mjENBL_ENERGY` set here): the actuators' work (actuator force times the velocity after
    the step, times dt), the damping's loss (damping times the velocity after the step
    squared, times dt: the implicit integrators' damping force acts on the new velocity),
    dry friction's and the other constraint rows' work (the forces solved in the step times
    their rows' velocity after it, `efc_J qvel`, times dt). The residual is the
    integrator's: first order in the time step."""
    flags = model.opt.enableflags
    model.opt.enableflags = flags | int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    try:
        mujoco.mj_forward(model, data)
        before = float(data.energy.sum())
        dt, damping = model.opt.timestep, model.dof_damping
        dofs = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        terms = dict.fromkeys(("actuators", "positive", "damping", "friction", "constraints"),
                              0.0)
        friction_row = int(mujoco.mjtConstraint.mjCNSTR_FRICTION_DOF)
        for k in range(steps):
            if controls is not None:
                data.ctrl[:] = controls[k]
            mujoco.mj_step(model, data)
            force, velocity = data.actuator_force, data.qvel[dofs]
            terms["actuators"] += float(force @ velocity) * dt
            terms["positive"] += float(positive_power(force[None], velocity[None],
                                                      damping[dofs])[0]) * dt
            terms["damping"] += float(damping @ (data.qvel * data.qvel)) * dt
            n = data.nefc
            rows = np.zeros(n)  # J qvel: each row's velocity after the step
            if n:
                mujoco.mj_mulJacVec(model, data, rows, data.qvel)
            power = data.efc_force[:n] * rows
            friction = data.efc_type[:n] == friction_row
            terms["friction"] -= float(power[friction].sum()) * dt
            terms["constraints"] += float(power[~friction].sum()) * dt
        mujoco.mj_forward(model, data)  # the energy of the state after the last step
        after = float(data.energy.sum())
    finally:
        model.opt.enableflags = flags
    return EnergyTerms(change=after - before, **terms)
