"""The compiled model: what the robot is, and that every shipped file simulates cleanly."""

from pathlib import Path

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from brachi.config import load_behaviour, load_scenario
from brachi.engine.trial import TrialRunner
from brachi.sim.task import PREFIX, Brachiation

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
BEHAVIOURS = sorted((ROOT / "behaviours").glob("*.yaml"))
ARM_BODIES = ("upper_arm", "forearm", "hand")


@pytest.fixture(scope="module")
def compiled() -> mujoco.MjModel:
    scenario, _ = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    task = Brachiation(scenario)
    return mjcf.Physics.from_mjcf_model(task.root_entity.mjcf_model).model.ptr


def test_twenty_force_limited_actuators(compiled: mujoco.MjModel) -> None:
    assert compiled.nu == 20
    assert all(compiled.actuator_forcelimited)
    assert np.all(compiled.actuator_forcerange[:, 1] > 0)
    assert len({compiled.actuator_trnid[i, 0] for i in range(compiled.nu)}) == 20
    for i in range(compiled.nu):
        assert compiled.jnt_type[compiled.actuator_trnid[i, 0]] == mujoco.mjtJoint.mjJNT_HINGE


def test_mass_and_standing_height(compiled: mujoco.MjModel) -> None:
    torso = compiled.body(f"{PREFIX}torso").id
    assert 18.0 <= compiled.body_subtreemass[torso] <= 22.0
    data = mujoco.MjData(compiled)
    mujoco.mj_kinematics(compiled, data)
    # standing height: sole to head top with the arms left out (they point up at qpos0)
    zs = []
    for g in range(compiled.ngeom):
        body = compiled.body(compiled.geom_bodyid[g]).name.removeprefix(PREFIX)
        if compiled.geom_bodyid[g] == 0 or body.startswith(ARM_BODIES):
            continue
        centre, half = compiled.geom_aabb[g, :3], compiled.geom_aabb[g, 3:]
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = centre + corners * half
        world = data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T
        zs.extend(world[:, 2])
    assert 0.9 <= max(zs) - min(zs) <= 1.1


def test_only_grips_hold_the_robot(compiled: mujoco.MjModel) -> None:
    names = [compiled.equality(i).name for i in range(compiled.neq)]
    assert sorted(names) == ["grip_l_a", "grip_l_b", "grip_r_a", "grip_r_b"]
    assert all(compiled.eq_type == mujoco.mjtEq.mjEQ_CONNECT)
    free = [j for j in range(compiled.njnt) if compiled.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    assert len(free) == 1  # the robot's root floats: nothing but the grips holds it up
    assert compiled.nmocap == 0


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_every_scenario_simulates_a_second_without_warnings(path: Path) -> None:
    scenario, tree = load_scenario(path)
    noisy = scenario.model_copy(
        update={"tracker": scenario.tracker.model_copy(update={"noise": 0.002})})
    runner = TrialRunner(noisy, tree)
    first, second = runner.run(seed=3), runner.run(seed=3)  # whole trials (> 1 s)
    assert runner.data.time > 1.0
    assert all(w.number == 0 for w in runner.data.warning), [
        (i, w.number) for i, w in enumerate(runner.data.warning) if w.number
    ]
    assert first.performance == second.performance  # noise repeats with the seed


@pytest.mark.parametrize("path", BEHAVIOURS, ids=lambda p: p.name)
def test_every_behaviour_file_loads(path: Path) -> None:
    tree = load_behaviour(path)
    assert "locomotion" in tree.coordinators
