"""The swing gait (`continuous.gait: swing`): a later move runs from the catch before to its
own, learns its release timing with the rest, and is measured for pace and energy."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from brachi.cli import app
from brachi.config import ConfigError, load_scenario
from brachi.engine.continuous import ContinuousRunner
from brachi.learning.moves import plan_for
from brachi.runs.folder import RunFolder

ROOT = Path(__file__).resolve().parents[2]
SWING = ROOT / "scenarios" / "swing.yaml"
PACE = ("catch_to_catch", "speed", "positive_work", "cost_of_transport", "peak_joint_speed")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("swing") / "run"
    result = CliRunner().invoke(app, ["learn", str(SWING), "--out", str(out), "--set",
                                      "ladder.count=6", "--set", "continuous.moves=5"])
    assert result.exit_code == 0, result.output
    return out


@pytest.fixture(scope="module")
def replayed(run_dir: Path) -> dict:
    out = run_dir / "replay"
    result = CliRunner().invoke(app, ["replay", str(run_dir), "--no-video", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return json.loads((out / "replay.json").read_text())


def loaded(run_dir: Path, bars: int):
    scenario, tree, learned, moves = RunFolder(run_dir).load([f"ladder.count={bars}",
                                                              "continuous.moves=1"])
    plan, _ = plan_for(scenario.ladder.axes, 0, learned, moves, scenario.robot.free_hand)
    return scenario, tree, plan


def test_every_later_move_is_learned_catch_to_catch(run_dir: Path) -> None:
    moves = json.loads((run_dir / "result.json").read_text())["moves"]
    assert [m["move"] for m in moves] == [1, 2, 3, 4]
    assert all(m["success"] and m["within_tolerance"] for m in moves)
    for m in moves:
        assert set(PACE) <= set(m)
        # a move's span starts at the catch before: no hanging, no secondary swing
        assert 0.7 < m["catch_to_catch"] < 1.6
        assert m["speed"] == pytest.approx(m["gap"] / m["catch_to_catch"])
        assert 10 < m["positive_work"] < 100  # J
        assert m["cost_of_transport"] == pytest.approx(
            m["positive_work"] / (19.8 * m["gap"]), rel=0.01)
    # the release's coefficient is learned with the others
    assert any(abs(m["coefficients"]["t2"] - 1.0) > 1e-3 for m in moves)


def test_replay_json_gives_pace_and_energy_per_move_and_in_total(
        run_dir: Path, replayed: dict) -> None:
    doc, dt = replayed, 0.002
    assert doc["moves_completed"] == 5 and not doc["fell"]
    moves = doc["moves"]
    for key in (*PACE, "approach_misalignment"):
        assert all(key in m for m in moves)
    first, later = moves[0], moves[1:]
    assert first["catch_to_catch"] is None and first["positive_work"] > 0  # from rest
    for before, move in zip(moves[:-1], later, strict=True):
        assert move["catch_to_catch"] == pytest.approx(move["catch_time"]
                                                       - before["catch_time"])
        # the rear hand let go release_delay x t2 after the catch before, to the step
        hold = move["release_time"] - before["catch_time"]
        assert abs(hold - 0.1 * move_t2(run_dir, move)) <= dt / 2 + 1e-9
    pace = doc["pace"]
    periodic = pace["periodic"]
    assert periodic["moves"] == 4 and periodic["distance"] == pytest.approx(1.6)
    assert periodic["time"] == pytest.approx(moves[-1]["catch_time"] - first["catch_time"])
    assert periodic["positive_work"] == pytest.approx(sum(m["positive_work"] for m in later))
    assert periodic["speed"] > 0.25
    total = pace["total"]
    assert total["positive_work"] == pytest.approx(periodic["positive_work"]
                                                   + first["positive_work"])
    assert pace["catch_to_catch"]["median"] == pytest.approx(
        float(np.median([m["catch_to_catch"] for m in later])))
    ratio = pace["peak_speed_ratio"]
    limits = pace["speed_limits"]
    assert ratio["ratio"] == pytest.approx(max(pace["peak_joint_speed"][j] / limits[j]
                                               for j in limits))
    assert ratio["ratio"] < 1.0  # every joint within its servo's no-load speed
    # the replay is the learning's simulation: each later move's pace as learned
    learned = json.loads((run_dir / "result.json").read_text())["moves"]
    for move, record in zip(later, learned, strict=True):
        assert abs(move["catch_time"] - record["catch_time"]) <= dt
        assert move["positive_work"] == record["positive_work"]
        assert move["catch_to_catch"] == record["catch_to_catch"]


def move_t2(run_dir: Path, move: dict) -> float:
    learned = json.loads((run_dir / "result.json").read_text())["moves"]
    return next(m for m in learned if m["to_bar"] == move["to_bar"])["coefficients"]["t2"]


def test_the_report_tables_and_plots_the_pace(run_dir: Path) -> None:
    page = (run_dir / "report.md").read_text()
    assert "catch to catch (s)" in page and "cost of transport" in page
    assert (run_dir / "figures" / "pace.png").is_file()


def test_moving_a_timing_coefficient_moves_the_catch(run_dir: Path) -> None:
    """The periodic move's timing is learned: its release (t2) and its kick (t3) move when
    it catches, from the same start at the catch before."""
    scenario, tree, plan = loaded(run_dir, 4)
    runner = ContinuousRunner(scenario, tree)
    start = runner.run_moves(1, plan=plan).starts[0]  # at move 0's catch
    learned = plan[1]

    def catch(**change) -> tuple[float | None, float]:
        move = runner.run_moves(1, plan=[{**learned, **change}], start=start).moves[0]
        return move.catch_time, move.release_time

    base, released = catch()
    assert base is not None and released == pytest.approx(
        start.time + round(0.1 * learned["t2"] / runner.dt) * runner.dt)
    later, later_release = catch(t2=learned["t2"] * 1.3)
    assert later_release > released and later is not None and later > base
    kick = [catch(t3=learned["t3"] * f)[0] for f in (0.96, 1.04)]
    assert all(t is not None for t in kick) and kick[0] != kick[1] and base not in kick


def test_the_swing_gait_on_the_c_engine_is_the_python_loops_to_the_bit(run_dir: Path) -> None:
    scenario, tree, plan = loaded(run_dir, 5)
    runs, starts = {}, {}
    for engine in ("c", "python"):
        runner = ContinuousRunner(scenario, tree, engine=engine)
        result = runner.run_moves(4, plan=plan, frame_rate=30.0, seed=1)
        later = runner.run_moves(1, plan=[plan[2]], start=result.starts[1], seed=1)
        runs[engine] = (result.summary(), result.frames, later.summary())
        starts[engine] = [(s.state, s.site_xpos, s.held, s.time) for s in result.starts]
    assert runs["c"][0]["moves_completed"] == 4
    assert runs["c"][0] == runs["python"][0] and runs["c"][2] == runs["python"][2]
    assert np.array_equal(runs["c"][1], runs["python"][1])
    for a, b in zip(starts["c"], starts["python"], strict=True):
        assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    # a move run from the start kept at the catch before is the run's own move, pace and all
    whole, part = runs["c"][0]["moves"][2], runs["c"][2]["moves"][0]
    for key in ("catch_time", "release_time", "catch_to_catch", "positive_work",
                "peak_joint_speed", "closest_approach", "approach_speed"):
        assert part[key] == whole[key]
    # what is measured past the catch nearly: the catch meter's 0.1 s and the tracker's
    # zero-phase filter reach past the next release, where the run goes on into the next
    # move (its own release timing) while the move alone lets go at its own and hangs on
    for key in ("catch_work", "catch_peak_force"):
        assert part[key] == pytest.approx(whole[key], rel=0.05)
    for name, value in whole["performance"].items():
        assert part["performance"][name] == pytest.approx(value, abs=1e-3)


def test_the_start_of_a_swing_move_is_its_catch_and_of_a_hang_move_its_release(
        run_dir: Path) -> None:
    scenario, tree, plan = loaded(run_dir, 3)
    swing = ContinuousRunner(scenario, tree).run_moves(1, plan=plan)
    assert swing.starts[0].time == swing.moves[0].catch_time
    assert swing.starts[0].grips.holding == {"l": 1, "r": 0}  # both hands still on
    hang_scenario, hang_tree = load_scenario(ROOT / "scenarios" / "continuous.yaml",
                                             ["ladder.count=3", "continuous.moves=1"])
    hang = ContinuousRunner(hang_scenario, hang_tree).run_moves(1, plan=plan[:1])
    assert hang.starts[0].time == pytest.approx(hang.moves[0].catch_time + 1.0)
    assert hang.starts[0].grips.holding == {"l": 1, "r": -1}


def test_a_release_timing_is_checked(tmp_path: Path) -> None:
    text = SWING.read_text().replace("gait: swing", "gait: hang")
    bad = tmp_path / "hang.yaml"
    bad.write_text(text.replace("behaviour: ../behaviours", f"behaviour: {ROOT}/behaviours"))
    with pytest.raises(ConfigError, match="release_timing"):
        load_scenario(bad)
    scenario, tree = load_scenario(SWING, ["continuous.secondary_from=3.7"])
    ContinuousRunner(scenario, tree)  # t2 (body rotation 1's) drives nothing from 3.7 s on
    text = SWING.read_text().replace("release_timing: t2", "release_timing: t3")
    played = tmp_path / "played.yaml"
    played.write_text(text.replace("behaviour: ../behaviours", f"behaviour: {ROOT}/behaviours"))
    scenario, tree = load_scenario(played)
    with pytest.raises(ValueError, match="leg stretch"):
        ContinuousRunner(scenario, tree)
