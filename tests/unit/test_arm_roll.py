"""behaviours/overhand_roll.yaml: over-hand's motion with each arm's roll scaled on its own."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from brachi.config.loader import load_behaviour, load_scenario
from brachi.control import desired_trajectories

ROOT = Path(__file__).resolve().parents[2]
JOINTS = [f"{name}_{side}" for side in ("l", "r") for name in
          ("hip_pitch", "knee", "shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")]
TIMES = np.arange(0.0, 6.88, 0.001)
ROLLS = {"r7": "shoulder_roll_l", "r8": "shoulder_roll_r"}  # free arm, supporting arm


def coefficients(seed: int) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    return {f"{kind}{k}": float(rng.uniform(0.5, 1.5)) for kind in "rt" for k in range(1, 7)}


def test_rolls_at_one_are_overhand_to_the_bit() -> None:
    overhand = load_behaviour(ROOT / "behaviours" / "overhand.yaml")
    roll = load_behaviour(ROOT / "behaviours" / "overhand_roll.yaml")
    assert roll.coefficient_names() == [*overhand.coefficient_names(), "r7", "r8"]
    for seed in range(3):
        values = coefficients(seed)
        np.testing.assert_array_equal(
            desired_trajectories(roll, JOINTS, {**values, "r7": 1.0, "r8": 1.0}, TIMES),
            desired_trajectories(overhand, JOINTS, values, TIMES))


def test_each_roll_coefficient_scales_its_arms_roll_alone() -> None:
    roll = load_behaviour(ROOT / "behaviours" / "overhand_roll.yaml")
    values = {**coefficients(7), "r7": 1.0, "r8": 1.0}
    one = desired_trajectories(roll, JOINTS, values, TIMES)
    for name, joint in ROLLS.items():
        more = desired_trajectories(roll, JOINTS, {**values, name: 1.5}, TIMES)
        rolled = JOINTS.index(joint)
        others = [j for j in range(len(JOINTS)) if j != rolled]
        np.testing.assert_array_equal(more[:, others], one[:, others])
        # the roll's knots are 0 at the locomotion's start and end: the coefficient scales it
        np.testing.assert_allclose(more[:, rolled], 1.5 * one[:, rolled], atol=1e-12)
        assert np.abs(one[:, rolled]).max() > 0.05


def test_random_ladders_learns_the_rolls_in_later_moves_only() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "random_ladders.yaml")
    assert not {"r7", "r8"} & set(scenario.learning.coefficients)  # the first move: over-hand's
    assert {"r7", "r8"} <= set(scenario.continuous.coefficients)
