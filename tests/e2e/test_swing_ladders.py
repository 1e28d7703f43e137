"""The shipped swing-gait scenarios on an irregular ladder and side-hand, learned and replayed:
what docs/design.md ("The swing gait") reports of them."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from brachi.cli import app

ROOT = Path(__file__).resolve().parents[2]


def learned_and_replayed(tmp: Path, name: str) -> tuple[dict, dict]:
    out = tmp / name
    learn = CliRunner().invoke(app, ["learn", str(ROOT / "scenarios" / f"{name}.yaml"), "--out",
                                     str(out), "--no-report"])
    replay = CliRunner().invoke(app, ["replay", str(out), "--no-video"])
    assert "Traceback" not in learn.output + replay.output
    return (json.loads((out / "result.json").read_text()),
            json.loads((out / "replay" / "replay.json").read_text()))


@pytest.mark.slow
def test_the_irregular_ladder_is_crossed_catch_to_catch(tmp_path: Path) -> None:
    result, replay = learned_and_replayed(tmp_path, "swing_irregular")
    moves = result["moves"]
    assert len(moves) == 8 and all(m["success"] for m in moves)
    assert replay["moves_completed"] == 9 and not replay["fell"]
    later = [m["catch_to_catch"] for m in replay["moves"][1:]]
    assert np.median(later) <= 1.8
    # the 0.46 m gap after the 0.34 m gap with a drop, the hard move: when its first attempts
    # do not catch, the move before is learned into tolerance again from its start
    # (continuous.backtrack), and the move before a backtrack is then within every tolerance
    hard = moves[5]
    assert (hard["gap"], hard["rise"]) == (0.46, 0.04) and hard["success"]
    backtracked = [m for m in moves if any(n.startswith("backtrack") for n in m["notes"])]
    assert all(m["within_tolerance"] for m in backtracked)
    assert all(m["catch_peak_force"] <= 5 * 194 for m in replay["moves"])


@pytest.mark.slow
def test_side_hand_swings_ten_bars_every_later_move_within_tolerance(tmp_path: Path) -> None:
    result, replay = learned_and_replayed(tmp_path, "swing_sidehand")
    moves = result["moves"]
    assert len(moves) == 9 and all(m["success"] and m["within_tolerance"] for m in moves)
    assert replay["moves_completed"] == 10 and not replay["fell"]
    assert max(m["catch_to_catch"] for m in replay["moves"][1:]) <= 2.0
    # the designed start's t4, learned by no move, is every move's
    assert {m["coefficients"]["t4"] for m in moves} == {0.70}
