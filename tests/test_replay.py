"""Continuous locomotion: learned coefficients carried move after move along the ladder."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from brachi.cli import app
from brachi.config import load_scenario
from brachi.replay import ContinuousRunner, mirrored

ROOT = Path(__file__).resolve().parents[1]
CONTINUOUS = ROOT / "scenarios" / "continuous.yaml"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("continuous") / "run"
    result = CliRunner().invoke(app, ["learn", str(CONTINUOUS), "--out", str(out),
                                      "--no-report"])
    assert result.exit_code == 0, result.output
    return out


def test_replay_of_a_short_ladder_completes_its_moves(run_dir: Path) -> None:
    result = CliRunner().invoke(app, ["replay", str(run_dir), "--bars", "4", "--no-video"])
    assert result.exit_code == 0, result.output
    doc = json.loads((run_dir / "replay" / "replay.json").read_text())
    assert doc["moves_completed"] == 3
    assert doc["fell"] is False
    assert [(m["from_bar"], m["to_bar"]) for m in doc["moves"]] == [(0, 1), (1, 2), (2, 3)]
    assert [m["free_hand"] for m in doc["moves"]] == ["left", "right", "left"]
    for move in doc["moves"]:
        assert 0.5 < move["bar_to_bar"] < 2.0
        assert move["catch_time"] > move["release_time"]


def test_replay_takes_learned_yaml_too(run_dir: Path, tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["replay", str(run_dir / "learned.yaml"), "--bars", "3",
                                      "--no-video", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "replay.json").read_text())["moves_completed"] == 2


def test_a_missing_hand_shows_no_catch() -> None:
    scenario, tree = load_scenario(CONTINUOUS, ["ladder.count=3"])
    runner = ContinuousRunner(scenario, tree)
    result = runner.replay(2)  # untuned: all coefficients 1, the free hand misses bar 1
    assert result.moves_completed == 0
    assert result.moves[0].catch_time is None and not result.moves[0].caught


def test_the_catch_is_read_from_the_wrist_sensor(run_dir: Path, monkeypatch) -> None:
    from brachi.runconfig import load_run

    scenario, tree, learned, _ = load_run(run_dir, ["ladder.count=3"])
    runner = ContinuousRunner(scenario, tree)
    assert runner.replay(1, first=learned).moves_completed == 1
    # a dead sensor: the gripper still closes on the bar, but the controller never learns it
    monkeypatch.setattr(runner.grips, "load", lambda data, side: 0.0)
    result = runner.replay(1, first=learned)
    assert result.moves_completed == 0
    assert any(e[1] == "close" and e[3] == 1 for e in runner.last_events)


def test_mirrored_names() -> None:
    assert mirrored("hand_l") == "hand_r"
    assert mirrored("shoulder_pitch_r") == "shoulder_pitch_l"
    assert mirrored("neck") == "neck"


@pytest.mark.slow
def test_the_periodic_move_is_learned_where_the_first_does_not_carry(tmp_path: Path) -> None:
    # a shorter secondary swing: the first move's coefficients miss the second bar
    sets = ["--set", "continuous.secondary_from=3.15", "--set", "ladder.count=8"]
    runner = CliRunner()
    out = tmp_path / "run"
    plain = runner.invoke(app, ["learn", str(CONTINUOUS), "--out", str(out), "--no-report",
                                *sets])
    assert plain.exit_code == 0, plain.output
    replay = runner.invoke(app, ["replay", str(out), "--no-video"])
    assert json.loads((out / "replay" / "replay.json").read_text())["moves_completed"] < 2
    assert replay.exit_code == 1
    out2 = tmp_path / "periodic"
    learned = runner.invoke(app, ["learn", str(CONTINUOUS), "--out", str(out2), "--no-report",
                                  *sets, "--set", "continuous.learn_periodic=true"])
    assert learned.exit_code == 0, learned.output
    doc = json.loads((out2 / "result.json").read_text())
    assert doc["periodic"]["success"]
    replay = runner.invoke(app, ["replay", str(out2), "--no-video"])
    assert replay.exit_code == 0, replay.output
    assert json.loads((out2 / "replay" / "replay.json").read_text())["moves_completed"] == 7


@pytest.mark.slow
def test_sidehand_continuous_locomotion_makes_at_least_two_moves(tmp_path: Path) -> None:
    scenario = ROOT / "scenarios" / "sidehand_continuous.yaml"
    runner = CliRunner()
    out = tmp_path / "run"
    learned = runner.invoke(app, ["learn", str(scenario), "--out", str(out), "--no-report"])
    assert learned.exit_code == 0, learned.output
    replay = runner.invoke(app, ["replay", str(out), "--bars", "4", "--no-video"])
    assert replay.exit_code == 0, replay.output
    doc = json.loads((out / "replay" / "replay.json").read_text())
    assert doc["moves_completed"] == 3 and not doc["fell"]
