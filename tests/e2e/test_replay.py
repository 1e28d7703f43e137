"""Continuous locomotion: moves learned one after another, then replayed from rest."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from brachi.cli import app
from brachi.config import load_scenario
from brachi.engine.continuous import ContinuousRunner
from brachi.engine.mirror import mirrored

ROOT = Path(__file__).resolve().parents[2]
CONTINUOUS = ROOT / "scenarios" / "continuous.yaml"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("continuous") / "run"
    result = CliRunner().invoke(app, ["learn", str(CONTINUOUS), "--out", str(out),
                                      "--no-report"])
    assert result.exit_code == 0, result.output
    (out.parent / "learn-output.txt").write_text(result.output)
    return out


def replay_doc(source: Path, out: Path, bars: int = 4) -> tuple[int, dict]:
    result = CliRunner().invoke(app, ["replay", str(source), "--bars", str(bars), "--no-video",
                                      "--out", str(out)])
    assert result.exit_code in (0, 1), result.output
    assert "Traceback" not in result.output
    return result.exit_code, json.loads((out / "replay.json").read_text())


def test_replay_records_each_move_and_stops_at_the_first_miss(run_dir: Path,
                                                              tmp_path: Path) -> None:
    code, doc = replay_doc(run_dir, tmp_path)
    moves = doc["moves"]
    assert doc["moves_completed"] >= 1
    assert code == (0 if doc["moves_completed"] == 3 else 1)  # 0 only when every move caught
    assert [(m["from_bar"], m["to_bar"]) for m in moves] == [
        (i, i + 1) for i in range(len(moves))]
    assert [m["free_hand"] for m in moves] == ["left", "right", "left"][:len(moves)]
    first = moves[0]  # the learned move itself
    assert first["caught"] and 1.02 <= first["bar_to_bar"] <= 1.38
    assert first["catch_time"] > first["release_time"]
    for move in moves[:doc["moves_completed"]]:
        assert move["caught"]
    for move in moves[doc["moves_completed"]:]:
        assert not move["caught"] and move["catch_time"] is None
        assert move["performance"]["d_hand"] > 0.0  # measured up to where the catch would be


def test_replay_takes_learned_yaml_too(run_dir: Path, tmp_path: Path) -> None:
    _, from_folder = replay_doc(run_dir, tmp_path / "a", bars=3)
    _, from_yaml = replay_doc(run_dir / "learned.yaml", tmp_path / "b", bars=3)
    assert from_yaml["moves"] == from_folder["moves"]


def test_every_later_move_is_learned_and_recorded(run_dir: Path) -> None:
    doc = json.loads((run_dir / "result.json").read_text())
    moves = doc["moves"]
    assert [m["move"] for m in moves] == list(range(1, 7))
    assert all(m["success"] for m in moves)
    assert [m["free_hand"] for m in moves] == ["right", "left"] * 3
    for m in moves:
        assert m["gap"] == pytest.approx(0.4) and m["rise"] == pytest.approx(0.0)
        assert m["n_trials"] == len(m["trials"]) and m["rail_events"] == len(m["notes"])
        assert [t["index"] for t in m["trials"]] == list(range(m["n_trials"]))  # running on
        assert m["trials"][-1]["held"]
    learned = yaml.safe_load((run_dir / "learned.yaml").read_text())
    assert [m["coefficients"] for m in learned["moves"]] == [m["coefficients"] for m in moves]
    assert [m["within_tolerance"] for m in learned["moves"]] == [
        m["within_tolerance"] for m in moves]


def test_a_later_move_is_called_learned_only_within_every_tolerance(run_dir: Path) -> None:
    """The output tells a held catch with every index within its tolerance (learned) from
    one outside it (caught and held); continuous.yaml's rule, catch_and_tolerance, ends a
    move only at the first."""
    moves = json.loads((run_dir / "result.json").read_text())["moves"]
    output = (run_dir.parent / "learn-output.txt").read_text()
    for m in moves:
        catch = m["trials"][m["catch_trial"]]
        assert catch["held"] and catch["cost"] == m["catch_cost"]
        assert m["within_tolerance"] == all(catch["within_tolerance"].values())
        assert m["outside_tolerance"] == [n for n, ok in catch["within_tolerance"].items()
                                          if not ok]
        line = next(x for x in output.splitlines() if x.startswith(f"move {m['move']} "))
        verdict = "learned in" if m["within_tolerance"] else "caught and held in"
        assert verdict in line, line
    learned = sum(m["within_tolerance"] for m in moves)
    summary = next(x for x in output.splitlines() if x.startswith("later moves:"))
    assert learned == len(moves)  # the rule: every index within its tolerance
    assert f"{len(moves)} later moves learned, every index within" in summary


def test_the_replay_crosses_the_eight_bars_as_the_moves_were_learned(
        run_dir: Path, tmp_path: Path) -> None:
    code, doc = replay_doc(run_dir, tmp_path, bars=8)
    assert code == 0 and doc["moves_completed"] == 7 and not doc["fell"]
    assert doc["mean_speed_y"] > 0
    learned = json.loads((run_dir / "result.json").read_text())["moves"]
    dt = 0.002
    for move, record in zip(doc["moves"][1:], learned, strict=True):
        # every trial of move k started from the state move k - 1's learned trial reached:
        # from rest, the replay is the same simulation
        assert move["coefficients_from"] == record["move"]
        assert abs(move["catch_time"] - record["catch_time"]) <= dt


def test_moves_on_the_c_engine_are_the_python_loops_to_the_bit(run_dir: Path) -> None:
    """Continuous locomotion on `mujoco.rollout` in chunks (the default) gives what one
    `mj_step` call a step gives: every move, the frames, each move's start state, the
    events; and so does a move run from such a start, as later moves are learned."""
    from brachi.learning.moves import plan_for
    from brachi.runs.folder import RunFolder

    overrides = ["ladder.count=5", "continuous.moves=1"]
    scenario, tree, learned, moves = RunFolder(run_dir).load(overrides)
    plan, _ = plan_for(scenario.ladder.axes, 0, learned, moves, scenario.robot.free_hand)
    runs, starts = {}, {}
    for engine in ("c", "python"):
        runner = ContinuousRunner(scenario, tree, engine=engine)
        result = runner.run_moves(4, plan=plan, frame_rate=30.0, seed=1)
        later = runner.run_moves(1, plan=[plan[2]], start=result.starts[1], seed=1)
        missed = runner.run_moves(1, seed=1)  # untuned: its closest approach from the rows
        runs[engine] = (result.summary(), result.frames, runner.last_events, later.summary(),
                        missed.summary())
        starts[engine] = [(s.state, s.site_xpos, s.held) for s in result.starts]
        assert (runner.steps_in_c > 0) == (engine == "c")
    assert runs["c"][0]["moves_completed"] == 4 and runs["c"][3]["moves_completed"] == 1
    assert runs["c"][4]["moves_completed"] == 0
    assert runs["c"][0] == runs["python"][0] and runs["c"][2:] == runs["python"][2:]
    assert np.array_equal(runs["c"][1], runs["python"][1])
    for a, b in zip(starts["c"], starts["python"], strict=True):
        assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_a_missing_hand_shows_no_catch() -> None:
    scenario, tree = load_scenario(CONTINUOUS, ["ladder.count=3", "continuous.moves=1"])
    runner = ContinuousRunner(scenario, tree)
    result = runner.run_moves(2)  # untuned: all coefficients 1, the free hand misses bar 1
    assert result.moves_completed == 0
    assert result.moves[0].catch_time is None and not result.moves[0].caught


def test_the_catch_is_read_from_the_wrist_sensor(run_dir: Path, monkeypatch) -> None:
    from brachi.runs.folder import RunFolder

    scenario, tree, learned, _ = RunFolder(run_dir).load(["ladder.count=3",
                                                          "continuous.moves=1"])
    runner = ContinuousRunner(scenario, tree)
    assert runner.run_moves(1, plan=[learned]).moves_completed == 1
    # a dead sensor: the gripper still closes on the bar, but the controller never learns it
    monkeypatch.setattr(runner.grips, "load", lambda data, side: 0.0)
    result = runner.run_moves(1, plan=[learned])
    assert result.moves_completed == 0
    assert any(e[1] == "close" and e[3] == 1 for e in runner.last_events)


def test_mirrored_names() -> None:
    assert mirrored("hand_l") == "hand_r"
    assert mirrored("shoulder_pitch_r") == "shoulder_pitch_l"
    assert mirrored("neck") == "neck"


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


def test_a_run_with_later_moves_makes_its_report(run_dir: Path) -> None:
    # the later moves learn other coefficients than the first (no t4): their records are
    # checked against those
    result = CliRunner().invoke(app, ["report", str(run_dir)])
    assert result.exit_code == 0, result.output
    assert (run_dir / "report.html").is_file()


@pytest.mark.slow
def test_under_catch_a_held_catch_outside_tolerance_is_caught_and_held_not_learned(
        tmp_path: Path) -> None:
    """continuous.yaml under `catch`, moves 1-3: move 3's first held catch has d_hand outside
    its tolerance (measured 2026-12-23); the run succeeds by its rule and says so."""
    result = CliRunner().invoke(app, [
        "learn", str(CONTINUOUS), "--out", str(tmp_path / "run"), "--no-report",
        "--set", "continuous.success=catch", "--set", "continuous.moves=4"])
    assert result.exit_code == 0, result.output
    moves = json.loads((tmp_path / "run" / "result.json").read_text())["moves"]
    outside = [m for m in moves if not m["within_tolerance"]]
    assert all(m["success"] for m in moves) and outside
    for m in outside:
        assert m["outside_tolerance"] and m["catch_cost"] == m["trials"][m["catch_trial"]]["cost"]
        line = next(x for x in result.output.splitlines() if x.startswith(f"move {m['move']} "))
        assert "caught and held in" in line and "not learned: " in line, line
    summary = next(x for x in result.output.splitlines() if x.startswith("later moves:"))
    assert (f"3 later moves caught and held; {3 - len(outside)} of them learned"
            in summary), summary
