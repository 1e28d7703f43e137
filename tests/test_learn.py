"""End to end: the paper's rule learns over-hand brachiation on the simulated robot."""

import json
from pathlib import Path

import pytest

from brachi.config import load_scenario
from brachi.learn.run import learn

ROOT = Path(__file__).resolve().parents[1]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


@pytest.mark.slow
def test_overhand_learns_within_five_steps(tmp_path: Path) -> None:
    scenario, tree = load_scenario(OVERHAND)
    result = learn(scenario, tree, tmp_path)
    doc = json.loads((tmp_path / "result.json").read_text())
    first = doc["trials"][0]
    assert first["coefficients"] == dict.fromkeys(first["coefficients"], 1.0)
    assert not first["caught"]  # the untuned controller misses
    assert doc["success"] and result.success
    assert doc["steps"] <= 5
    last = doc["trials"][-1]
    assert last["caught"] and last["held"]
    assert doc["n_trials"] == len(doc["trials"]) == len(
        (tmp_path / "trials.jsonl").read_text().splitlines())
    assert 0.5 < last["bar_to_bar"] < 2.0


@pytest.mark.slow
@pytest.mark.parametrize("override", ["ladder.spacing=0.44", "robot.mass_scale=1.1"])
def test_overhand_learns_when_the_task_changes(override: str) -> None:
    scenario, tree = load_scenario(OVERHAND, [override])
    result = learn(scenario, tree, None)
    assert result.success, result.message
    assert result.steps <= 5


SIDEHAND = ROOT / "scenarios" / "sidehand.yaml"


@pytest.mark.slow
def test_sidehand_learns_from_the_redesigned_behaviours(tmp_path: Path) -> None:
    scenario, tree = load_scenario(SIDEHAND)
    result = learn(scenario, tree, tmp_path)
    first = result.trials[0]
    assert not first["caught"]  # all coefficients 1 do not already catch
    assert result.success and result.steps <= 6
    assert result.trials[-1]["held"]


@pytest.mark.slow
def test_sidehand_learns_at_a_wider_spacing() -> None:
    scenario, tree = load_scenario(SIDEHAND, ["ladder.spacing=0.44"])
    result = learn(scenario, tree, None)
    assert result.success, result.message
    assert result.steps <= 6
