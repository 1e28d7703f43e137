"""`brachi.runs.folder.RunFolder`: the later moves' records keep their safety rails."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from brachi.config import ConfigError, load_scenario
from brachi.runs.folder import LEARNED_MOVE_KEYS, RunFolder

ROOT = Path(__file__).resolve().parents[2]


def _move(k: int, notes: list[str]) -> dict:
    return {"move": k, "from_bar": k, "to_bar": k + 1, "free_hand": "right", "gap": 0.4,
            "rise": 0.0, "success": False, "within_tolerance": False, "coefficients": {"r3": 1.1},
            "notes": notes,
            "rail_events": len(notes), "n_trials": 7, "steps": 2, "start_from": k - 1,
            "start_why": "the move before", "bar_to_bar": None}


def test_the_moves_record_keeps_each_moves_rail_events(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    folder.write_result({"success": True, "rail_events": 0, "notes": []})
    folder.write_learned({"coefficients": {"r3": 1.0}})
    notes = ["step 1: the cost rose from 1 to 2; a step now moves a coefficient at most 0.25"]
    folder.add_moves([_move(1, notes)])
    move = folder.read_result()["moves"][0]
    assert move["notes"] == notes and move["rail_events"] == 1 and move["n_trials"] == 7
    learned = yaml.safe_load((tmp_path / "learned.yaml").read_text())
    assert learned["moves"] == [{k: _move(1, notes)[k] for k in LEARNED_MOVE_KEYS}]


def test_a_learned_yaml_whose_moves_are_not_moves_is_refused(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    folder.write_resolved_config(*load_scenario(ROOT / "scenarios" / "overhand.yaml"))
    (tmp_path / "learned.yaml").write_text("coefficients: {r3: 1.0}\nmoves: [1, 2]\n")
    with pytest.raises(ConfigError, match="moves"):
        folder.load()
