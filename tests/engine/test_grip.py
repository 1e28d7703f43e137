"""The gripper closes only where a real one could; the servos keep to their speed limits."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialRunner
from brachi.sim.grip import NO_BAR, CatchMeter, GripState
from brachi.sim.task import hang

ROOT = Path(__file__).resolve().parents[2]
TARGET = 1


@pytest.fixture(scope="module")
def runner() -> TrialRunner:
    scenario, tree = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    return TrialRunner(scenario, tree)


def place(runner: TrialRunner, offset, velocity=(0.0, 0.0, 0.0)) -> int:
    """Put the robot (at its design pose, arms up) so the target bar's axis lies at `offset`
    (m, in the free hand's frame: x along the grip axis, z the palm's normal) from the free
    hand's grip site, the whole robot moving at `velocity` (m/s); the bar the jaw would close
    on, or NO_BAR."""
    model, data, grips = runner.model, runner.data, runner.grips
    mujoco.mj_resetData(model, data)
    mujoco.mj_kinematics(model, data)
    site = grips.site[runner.free]
    frame = data.site_xmat[site].reshape(3, 3)
    bar = np.array([data.site_xpos[site][0], *grips.bars[TARGET]])
    shift = bar - frame @ np.asarray(offset, float) - data.site_xpos[site]
    data.qpos[0:3] += shift
    data.qvel[0:3] = velocity
    mujoco.mj_forward(model, data)
    return grips.in_jaw(model, data, GripState(), runner.free)


def test_the_jaw_closes_on_a_bar_in_front_of_the_palm(runner: TrialRunner) -> None:
    assert place(runner, (0.0, 0.0, 0.015)) == TARGET  # 1.5 cm in front of the grip site
    assert place(runner, (0.0, 0.02, 0.0)) == TARGET  # beside it, level with it
    assert place(runner, (0.0, 0.0, -0.008)) == TARGET  # past it, short of the palm


def test_the_jaw_refuses_a_bar_behind_the_hand(runner: TrialRunner) -> None:
    # 2 cm from the grip site, within reach, but on the back side of the palm's surface
    assert place(runner, (0.0, 0.0, -0.02)) == NO_BAR
    assert place(runner, (0.0, 0.012, -0.02)) == NO_BAR


def test_the_jaw_refuses_a_bar_3_cm_away(runner: TrialRunner) -> None:
    assert runner.scenario.grip.reach == 0.025
    assert place(runner, (0.0, 0.0, 0.03)) == NO_BAR
    assert place(runner, (0.0, 0.0, 0.024)) == TARGET


def test_the_jaw_refuses_a_hand_moving_too_fast(runner: TrialRunner) -> None:
    limit = runner.scenario.grip.max_speed
    along_bar = np.array([1.0, 0.0, 0.0])  # sliding along the bar: neither toward nor away
    assert place(runner, (0.0, 0.0, 0.01), 0.9 * limit * along_bar) == TARGET
    assert place(runner, (0.0, 0.0, 0.01), 1.1 * limit * along_bar) == NO_BAR


def test_the_jaw_waits_while_the_bar_is_still_going_deeper(runner: TrialRunner) -> None:
    # the bar 1 cm above the grip site: a hand rising toward it has not reached its deepest
    assert place(runner, (0.0, 0.0, 0.01), (0.0, 0.0, 0.3)) == NO_BAR
    assert place(runner, (0.0, 0.0, 0.01), (0.0, 0.0, -0.3)) == TARGET


def test_a_closed_grip_is_a_pin_about_the_bar_axis(runner: TrialRunner) -> None:
    """After closing off-centre in the jaw, both pin points lie on the bar's axis."""
    model, data, grips = runner.model, runner.data, runner.grips
    assert place(runner, (0.0, 0.01, 0.01)) == TARGET
    state = GripState()
    grips.close(model, data, state, runner.free, TARGET)
    mujoco.mj_forward(model, data)
    for eq in grips.eq[runner.free]:
        world = model.eq_data[eq, 3:6]
        np.testing.assert_allclose(world[1:], grips.bars[TARGET], atol=1e-12)
        body = data.xpos[grips.hand_body[runner.free]]
        rot = data.xmat[grips.hand_body[runner.free]].reshape(3, 3)
        np.testing.assert_allclose(body + rot @ model.eq_data[eq, 0:3], world, atol=1e-12)


def test_the_catch_meter_reads_the_catching_grips_own_rows(runner: TrialRunner) -> None:
    """The meter's power is the catching grip's equality rows' force times velocity, whatever
    else the solver has rows for (the other hand's grip, joint friction and limits, contacts),
    as those change from step to step."""
    model, data, grips = runner.model, runner.data, runner.grips
    state = hang(model, data, grips, runner.scenario, dict.fromkeys(runner.joints, 0.0))
    support = next(s for s in grips.eq if s != runner.free)
    meter = CatchMeter(model, grips, runner.free)
    ctrl = np.where(np.arange(model.nu) % 2 == 0, 2.5, -2.5)  # into the joints' limits
    kinds, seen, work = set(), 0, 0.0
    for step in range(600):
        if step == 200:
            grips.open(data, state, runner.free)
        if step == 400:
            grips.open(data, state, support)
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data)
        meter.step(data)
        mine = np.isin(data.efc_id, grips.eq[runner.free]) & (
            data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        work += float(data.efc_force[mine] @ data.efc_vel[mine]) * meter.dt
        assert meter.work == work
        kinds |= set(data.efc_type.tolist())
        seen += int(mine.any())
    assert seen == 200 and int(mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT) in kinds


def commanded_step_speed(runner: TrialRunner, joint: str, target: float,
                         back_emf: bool = True) -> float:
    """Peak |speed| (rad/s) of `joint` over 0.5 s after its set-point jumps to `target` (rad),
    the robot hanging by its other hand."""
    model, data = runner.model, runner.data
    damping = model.dof_damping.copy()
    i = runner.joints.index(joint)
    dof = model.jnt_dofadr[model.actuator_trnid[i, 0]]
    try:
        if not back_emf:
            model.dof_damping[dof] = 0.5  # friction damping only
        posture = dict.fromkeys(runner.joints, 0.0)
        state = hang(model, data, runner.grips, runner.scenario, posture)
        runner.grips.open(data, state, runner.free)
        data.ctrl[i] = target
        peak = 0.0
        for _ in range(int(0.5 / model.opt.timestep)):
            mujoco.mj_step(model, data)
            peak = max(peak, abs(float(data.qvel[dof])))
        return peak
    finally:
        model.dof_damping[:] = damping


def test_the_servo_speed_limit_holds_on_a_commanded_step(runner: TrialRunner) -> None:
    joint = "shoulder_yaw_l"
    limit = float(runner.speed_limits[runner.joints.index(joint)])
    assert limit == 8.0  # the yaw servo's no-load speed, rad/s (gorilla_ii.xml)
    peak = commanded_step_speed(runner, joint, 1.5)
    assert 0.8 * limit < peak <= limit
    # the same servo without its back-EMF (a torque source) would run past it
    assert commanded_step_speed(runner, joint, 1.5, back_emf=False) > 1.5 * limit


def test_every_servo_declares_a_speed_limit_that_its_damping_enforces(runner) -> None:
    model = runner.model
    for i, joint in enumerate(runner.joints):
        dof = model.jnt_dofadr[model.actuator_trnid[i, 0]]
        stall, no_load = model.actuator_forcerange[i, 1], model.actuator_user[i, 0]
        assert 4.0 <= no_load <= 12.0, joint
        # back-EMF damping = stall torque / no-load speed, on top of 0.5 N m s of friction
        assert model.dof_damping[dof] == pytest.approx(0.5 + stall / no_load), joint
