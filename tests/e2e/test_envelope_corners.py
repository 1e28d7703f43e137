"""The first move learns at the envelope's corners, on targets resolved for each geometry."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from brachi.config import load_scenario
from brachi.measure.targets import at_geometry, resolved

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


@pytest.mark.slow
def test_the_first_move_learns_at_each_corner_of_the_envelope(invoke, tmp_path: Path) -> None:
    out = tmp_path / "corners"
    done = invoke("envelope", OVERHAND, "--gaps", "0.30,0.50", "--rises", "-0.08,0.08",
                  "--workers", "1", "--out", out)
    assert done.exit_code == 0, done.output  # 0: every cell learned
    rows = [json.loads(line) for line in (out / "envelope.jsonl").read_text().splitlines()]
    cells = [r for r in rows if r["kind"] == "grid"]
    assert sorted((r["gap"], r["rise"]) for r in cells) == [
        (0.3, -0.08), (0.3, 0.08), (0.5, -0.08), (0.5, 0.08)]
    scenario, _ = load_scenario(OVERHAND)
    tolerance = {n: i.tolerance for n, i in scenario.indices.items()}
    for row in cells:
        assert row["success"] and row["trials"] <= 25
        assert row["first_cost"] > 1.0  # the untuned motion misses there: a real learning
        run = invoke("learn", OVERHAND, "--ladder", out / "grid" / row["ladder_file"],
                     "--out", tmp_path / row["cell"])
        assert run.exit_code == 0, run.output
        result = json.loads((tmp_path / row["cell"] / "result.json").read_text())
        here = resolved(at_geometry(scenario, row["gap"], row["rise"]))
        assert result["targets"] == pytest.approx(here)  # judged on this geometry's targets
        won = result["trials"][result["first_success"]]
        assert won["held"] and all(abs(e) <= tolerance[n] for n, e in won["error"].items())
