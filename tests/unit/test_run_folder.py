"""`brachi.run_folder.RunFolder`: the periodic move's record keeps its safety rails."""

from __future__ import annotations

from pathlib import Path

import yaml

from brachi.run_folder import RunFolder


def test_the_periodic_record_counts_its_rail_events(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    folder.write_result({"success": True, "rail_events": 0, "notes": []})
    folder.write_learned({"r3": 1.0})
    notes = ["step 1: the cost rose from 1 to 2; a step now moves a coefficient at most 0.25"]
    folder.add_periodic(False, "no held catch within 7 trials", 2, 7, {"r3": 1.1}, [], notes)
    periodic = folder.read_result()["periodic"]
    assert periodic["notes"] == notes and periodic["rail_events"] == 1
    assert not periodic["success"] and periodic["n_trials"] == 7
    learned = yaml.safe_load((tmp_path / "learned.yaml").read_text())
    assert learned["periodic"] == {"r3": 1.1} and learned["periodic_success"] is False
