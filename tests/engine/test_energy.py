"""The servos' mechanical work against MuJoCo's own energy (`mjENBL_ENERGY`).

On a contact-free swing (the robot hanging by both grips from the start bar, pumping with its
legs for 4.8 s: the over-hand tree's preliminary swing) the actuators' work minus the damping's
(the servos' back-EMF and gear friction) and dry friction's losses, plus the grips' pin
constraints' work, is the change of MuJoCo's energy (potential + kinetic) but for what the
integrator explains: a residual of first order in the time step. Measured: -0.386 J at the
shipped 2 ms, -0.187 J at 1 ms, -0.092 J at 0.5 ms, against an energy change of 5.17 J and
677 J of actuator work (of which the damping takes 671 J); the residual halves with the step.
"""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialRunner
from brachi.sim.energy import balance, positive_power, running_sum

ROOT = Path(__file__).resolve().parents[2]
SWING = 4.8  # s of the preliminary swing, before the free hand lets go at 4.88 s


def swing_terms(timestep: float):
    overrides = [] if timestep == 0.002 else [f"trial.timestep={timestep}"]
    scenario, tree = load_scenario(ROOT / "scenarios" / "overhand.yaml", overrides)
    runner = TrialRunner(scenario, tree, engine="python")
    desired = runner.set_points(runner.coefficients())
    steps = int(round(SWING / runner.dt))
    with runner.stepper() as stepper:
        stepper.hang(scenario, dict(zip(runner.joints, desired[0], strict=True)))
        terms = balance(runner.model, runner.data, steps, desired[:steps])
        contacts = runner.data.ncon
    return terms, contacts, runner


@pytest.fixture(scope="module")
def terms() -> dict:
    return {dt: swing_terms(dt) for dt in (0.002, 0.001)}


def test_the_work_of_every_force_is_the_energy_change_but_for_the_integrator(terms) -> None:
    coarse, contacts, runner = terms[0.002]
    assert contacts == 0 and runner.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY == 0
    # the servos work hard against their own back-EMF: most of the work is damping's
    assert coarse.actuators > 600 and coarse.damping > 0.95 * coarse.actuators
    assert 4.0 < coarse.change < 6.5  # the swing pumped in about 5 J
    net = coarse.actuators - coarse.damping - coarse.friction + coarse.constraints
    assert abs(net - coarse.change) == pytest.approx(abs(coarse.residual))
    # the residual: under 0.5 J of a 5 J change at the shipped 2 ms step (0.06 % of the
    # actuators' work), and it is the integrator's: it halves when the step does
    assert abs(coarse.residual) < 0.5
    fine = terms[0.001][0]
    assert 0.4 < fine.residual / coarse.residual < 0.6
    # without the damping's loss the books do not close by two orders of magnitude
    assert abs(coarse.actuators - coarse.change) > 100 * abs(coarse.residual)


def test_positive_work_is_the_servo_torques_driving_part(terms) -> None:
    coarse = terms[0.002][0]
    assert 0 < coarse.positive < coarse.actuators
    # servo by servo and step by step: never less than the net work the servos put in
    assert coarse.positive >= coarse.actuators - coarse.damping - 1e-9


def test_positive_power_and_the_running_sum_split_anywhere() -> None:
    rng = np.random.default_rng(3)
    force, velocity = rng.normal(size=(500, 20)) * 30, rng.normal(size=(500, 20)) * 3
    damping = rng.uniform(2, 16, size=20)
    power = positive_power(force, velocity, damping)
    torque = force - damping * velocity
    assert np.allclose(power, np.maximum(torque * velocity, 0).sum(axis=1))
    # a row's value does not depend on the rows around it (the engines meter chunks)
    assert np.array_equal(power[100:200], positive_power(force[100:200], velocity[100:200],
                                                         damping))
    # a sum carried over a split is the sum taken at once, to the bit
    whole = running_sum(0.0, power)
    for cut in (1, 137, 499):
        assert running_sum(running_sum(0.0, power[:cut]), power[cut:]) == whole
