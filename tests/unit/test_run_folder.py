"""`brachi.runs.folder.RunFolder` and the records written into it: the later moves' records
keep their safety rails."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from brachi.config import ConfigError, load_scenario
from brachi.learning.session import LearnResult, learned_record, result_record
from brachi.runs import RunFolder
from brachi.runs.records import LearnedMove

ROOT = Path(__file__).resolve().parents[2]


def _move(k: int, notes: list[str]) -> dict:
    return {"move": k, "from_bar": k, "to_bar": k + 1, "free_hand": "right", "gap": 0.4,
            "rise": 0.0, "success": False, "message": "no held catch within 7 trials",
            "start_from": k - 1, "start_why": "the move before", "attempts": 1,
            "reused": False, "learner": "damped", "steps": 2, "n_trials": 7,
            "coefficients": {"r3": 1.1}, "cost": [1.5, 1.2], "catch_time": None,
            "bar_to_bar": None, "catch_trial": None, "catch_cost": None,
            "within_tolerance": False, "outside_tolerance": [], "notes": notes,
            "rail_events": len(notes), "trials": []}


def test_the_moves_record_keeps_each_moves_rail_events(tmp_path: Path) -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    result = LearnResult(success=True, steps=1, n_trials=0, coefficients={"r3": 1.0})
    notes = ["step 1: the cost rose from 1 to 2; a step now moves a coefficient at most 0.25"]
    folder = RunFolder(tmp_path)
    folder.write_result(result_record(scenario, result, moves=[_move(1, notes)]))
    folder.write_learned(learned_record(scenario, result, moves=[_move(1, notes)]))
    move = folder.read_result()["moves"][0]
    assert move["notes"] == notes and move["rail_events"] == 1 and move["n_trials"] == 7
    learned = yaml.safe_load((tmp_path / "learned.yaml").read_text())
    assert learned["moves"] == [{k: _move(1, notes)[k] for k in LearnedMove.model_fields}]


def test_a_learned_yaml_whose_moves_are_not_moves_is_refused(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    folder.write_resolved_config(*load_scenario(ROOT / "scenarios" / "overhand.yaml"))
    (tmp_path / "learned.yaml").write_text("coefficients: {r3: 1.0}\nmoves: [1, 2]\n")
    with pytest.raises(ConfigError, match="moves"):
        folder.load()
