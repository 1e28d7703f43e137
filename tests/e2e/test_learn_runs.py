"""End to end: the paper's rule drives the shipped motions to their targets on the simulated
robot, and nothing but the rule does it (issue 13's bar: a real miss, the pure rule, falling
errors, a physical catch)."""

import json
from pathlib import Path

import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialRunner
from brachi.envs.dm import robot_mass
from brachi.jobs import learn_run

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SIDEHAND = ROOT / "scenarios" / "sidehand.yaml"


def assert_learned_honestly(doc: dict, runner: TrialRunner, max_steps: int,
                            bar_to_bar: tuple[float, float]) -> None:
    """result.json `doc` of a learn run shows learning, not a threshold accident."""
    trials = doc["trials"]
    first = trials[0]
    assert first["coefficients"] == dict.fromkeys(first["coefficients"], 1.0)
    assert first["closest_approach"] >= 0.08, "the untuned motion must miss by a real margin"
    assert not any(t["caught"] for t in trials if t["step"] == 1), "no step-1 probe catches"
    assert doc["success"] and doc["steps"] <= max_steps, doc["message"]
    assert doc["rail_events"] == 0 and doc["notes"] == [], doc["notes"]
    costs = [t["cost"] for t in trials if t["role"] == "current"]
    assert all(b < a for a, b in zip(costs, costs[1:], strict=False)), costs
    last = trials[-1]
    assert last["caught"] and last["held"] and all(last["within_tolerance"].values())
    assert bar_to_bar[0] <= doc["bar_to_bar"] <= bar_to_bar[1]
    weight = robot_mass(runner.model) * 9.81
    limits = dict(zip(runner.joints, runner.speed_limits, strict=True))
    for trial in trials:
        if trial["caught"]:
            assert abs(trial["catch_work"]) <= 3.0, trial["catch_work"]
            assert trial["catch_peak_force"] <= 5 * weight, trial["catch_peak_force"]
        for joint, speed in trial["peak_joint_speed"].items():
            assert speed <= limits[joint], (joint, speed, limits[joint])


@pytest.mark.slow
def test_overhand_is_learned_by_the_pure_rule(learned_run: Path, learned_overhand) -> None:
    scenario, tree = load_scenario(OVERHAND)
    doc = json.loads((learned_run / "result.json").read_text())
    assert doc["n_trials"] == len(doc["trials"]) == len(
        (learned_run / "trials.jsonl").read_text().splitlines()) == learned_overhand.n_trials
    assert_learned_honestly(doc, TrialRunner(scenario, tree), 3, (1.02, 1.38))


@pytest.mark.slow
def test_sidehand_is_learned_and_slower_than_overhand(tmp_path: Path, learned_overhand) -> None:
    scenario, tree = load_scenario(SIDEHAND)
    learn_run(tmp_path, scenario, tree)
    doc = json.loads((tmp_path / "result.json").read_text())
    assert_learned_honestly(doc, TrialRunner(scenario, tree), 5, (1.30, 1.76))
    overhand = learned_overhand.trials[-1]["bar_to_bar"]
    assert doc["bar_to_bar"] > overhand  # the paper: 1.53 s side-hand against 1.20 s


@pytest.mark.slow
@pytest.mark.parametrize("override", ["ladder.spacing=0.368", "robot.mass_scale=1.1"])
def test_overhand_learns_when_the_task_changes(override: str, tmp_path: Path) -> None:
    """Two cells of the robustness set (spacing -8 %, mass x1.1) that the rule does learn."""
    scenario, tree = load_scenario(OVERHAND, [override])
    learn_run(tmp_path, scenario, tree)
    doc = json.loads((tmp_path / "result.json").read_text())
    assert doc["success"] and doc["steps"] <= 5, doc["message"]
    assert doc["rail_events"] == 0
    last = doc["trials"][-1]
    assert last["held"] and all(last["within_tolerance"].values())
    assert np.isfinite(last["cost"])


@pytest.mark.slow
def test_jacobian_learns_the_widest_spacing_of_the_robustness_set(tmp_path: Path) -> None:
    """Spacing +15 % (0.46 m), noise off, within the sweep's 25 trials, learning the paper's
    six coefficients to the 0.40 m targets (as over-hand did before its targets followed the
    geometry): the kick's timing t3 sits at its lower bound there, and the step is solved
    with it held at that bound."""
    scenario, tree = load_scenario(OVERHAND, ["ladder.spacing=0.46"])
    paper = scenario.learning.model_copy(update={"coefficients": ["r3", "r4", "r5", "r6", "t3",
                                                                  "t4"]})
    scenario = scenario.model_copy(update={"targets": None, "learning": paper})
    result = learn_run(tmp_path, scenario, tree, learner="jacobian")
    doc = json.loads((tmp_path / "result.json").read_text())
    assert result.n_trials <= 25 and doc["success"], doc["message"]
    last = doc["trials"][-1]
    assert last["role"] == "current" and last["held"] and all(last["within_tolerance"].values())
    assert any("t3 past its bound; held at the bound" in note for note in doc["notes"])
    assert last["coefficients"]["t3"] == pytest.approx(0.25)
