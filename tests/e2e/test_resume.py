"""A killed learn run loses nothing: `brachi learn --resume RUN_DIR` feeds the recorded trials
back to the learner (checked against what it proposes, not simulated again) and goes on, to
the same end as a run never interrupted."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brachi.config import ConfigError
from brachi.jobs import learn_run
from brachi.runs import RunFolder, resume_run

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


def brachi(*args: str, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(ROOT)}  # this checkout
    return subprocess.Popen([sys.executable, "-m", "brachi", *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def lines(path: Path) -> list[str]:
    return path.read_text().splitlines() if path.exists() else []


@pytest.mark.slow
def test_a_killed_run_resumes_to_the_same_end(tmp_path: Path, learned_run: Path) -> None:
    reference = learned_run  # the whole run, not killed
    whole = json.loads((reference / "result.json").read_text())
    n = whole["n_trials"]
    assert whole["success"] and n > 6  # a whole step, then the current point that catches

    run = tmp_path / "run"
    proc = brachi("learn", str(OVERHAND), "--out", str(run), "--no-report", "--workers", "1",
                  cwd=tmp_path)
    deadline = time.monotonic() + 120
    while len(lines(run / "trials.jsonl")) < 3 and proc.poll() is None:
        assert time.monotonic() < deadline, "the run wrote no trials"
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.communicate()
    assert proc.returncode == -signal.SIGKILL
    done = len(lines(run / "trials.jsonl"))
    assert 3 <= done < n and not (run / "result.json").exists()
    with open(run / "trials.jsonl", "a") as log:  # a kill in the middle of a line, too
        log.write(f'{{"index": {done}, "step": 1, "role": "pro')

    resumed = brachi("learn", "--resume", str(run), "--no-report", cwd=tmp_path)
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    assert f"resuming {run}: {done} recorded trials" in err

    doc = json.loads((run / "result.json").read_text())
    assert doc["success"] and doc["coefficients"] == whole["coefficients"]
    records = [json.loads(line) for line in lines(run / "trials.jsonl")]
    assert [r["index"] for r in records] == list(range(n))  # none lost, none twice
    assert lines(run / "trials.jsonl") == lines(reference / "trials.jsonl")
    assert doc["trials"] == records
    assert (run / "learned.yaml").read_text() == (reference / "learned.yaml").read_text()


@pytest.fixture(scope="module")
def short_run(invoke, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished run of two trials, with the config.json `brachi learn` writes."""
    run = tmp_path_factory.mktemp("short") / "run"
    assert invoke(*["learn", str(OVERHAND), "--out", str(run), "--max-trials",
                                    "2", "--no-report", "--workers", "1"]).exit_code == 1
    return run


def test_config_json_records_the_learner_and_the_budget(short_run: Path) -> None:
    config = RunFolder(short_run).read_settings()
    assert config.scenario_file == str(OVERHAND) and config.overrides == []
    assert config.learner == "damped" and config.max_trials == 2


def test_resuming_a_finished_run_simulates_nothing(short_run: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    before = (short_run / "trials.jsonl").read_text()
    resumed = resume_run(short_run)
    scenario, tree, config, recorded = (resumed.scenario, resumed.tree, resumed.settings,
                                        resumed.trials)
    assert [r["index"] for r in recorded] == [0, 1]

    def no_trial(*args: object, **kwargs: object) -> None:
        raise AssertionError("a recorded trial was simulated again")

    monkeypatch.setattr("brachi.engine.trial.TrialRunner.run", no_trial)
    result = learn_run(short_run, scenario, tree, max_trials=config.max_trials, resume=recorded)
    assert result.trials == recorded and not result.success
    assert (short_run / "trials.jsonl").read_text() == before


def test_a_recorded_trial_the_learner_does_not_ask_for_is_an_error(short_run: Path,
                                                                   tmp_path: Path) -> None:
    resumed = resume_run(short_run)
    scenario, tree, recorded = resumed.scenario, resumed.tree, resumed.trials
    recorded[1]["coefficients"]["r3"] += 1e-12
    with pytest.raises(ConfigError) as err:
        learn_run(tmp_path, scenario, tree, max_trials=2, resume=recorded)
    assert str(err.value).startswith(f"{tmp_path / 'trials.jsonl'}:2:1: coefficients: trial 1 "
                                     "was recorded with coefficients")
    assert "the scenario, the learner or brachi changed since the run started" in str(err.value)


def test_a_changed_scenario_is_refused(short_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    for name in ("trials.jsonl", "resolved_config.json"):
        (run / name).write_text((short_run / name).read_text())
    RunFolder(run).write_settings(OVERHAND, ["ladder.spacing=0.44"], learner="newton",
                                max_trials=2)
    with pytest.raises(ConfigError, match="the scenario changed since the run started"):
        resume_run(run)


def _record(index: int) -> str:
    """A trials.jsonl line of trial `index` (a missed trial's numbers)."""
    return json.dumps({
        "index": index, "step": 1, "role": "current", "fingerprint": "overhand/0123456789abcdef",
        "coefficients": {"r3": 1.0},
        "performance": {"d_hand": 0.1}, "error": {"d_hand": -0.1},
        "within_tolerance": {"d_hand": False}, "cost": 1.0, "caught": False, "held": False,
        **dict.fromkeys(("catch_time", "release_time", "bar_to_bar", "failure",
                         "closest_approach", "approach_speed", "approach_misalignment",
                         "catch_work", "catch_peak_force")),
        "peak_joint_speed": {}, "peak_torque": {}})


def test_recorded_trials_leave_out_a_line_cut_short(tmp_path: Path) -> None:
    log = tmp_path / "trials.jsonl"
    log.write_text(f"{_record(0)}\n{_record(1)}\n{_record(2)[:30]}")
    assert [r["index"] for r in RunFolder(tmp_path).read_trials()] == [0, 1]
    log.write_text(f"{_record(0)}\n{_record(1)[:-1]}\n{_record(2)}\n")
    with pytest.raises(ConfigError, match=r"trials.jsonl:2:\d+: not a JSON trial record"):
        RunFolder(tmp_path).read_trials()
    log.write_text(f"{_record(0)}\n{_record(2)}\n")
    with pytest.raises(ConfigError, match=r"trials.jsonl:2:1: index: expected the record of "
                                          r"trial 1"):
        RunFolder(tmp_path).read_trials()
    bad = _record(1).replace('"cost": 1.0', '"cost": "x"')
    log.write_text(f"{_record(0)}\n{bad}\n")
    with pytest.raises(ConfigError, match=r"trials.jsonl:2:223: cost: must be a number"):
        RunFolder(tmp_path).read_trials()
    assert RunFolder(tmp_path / "nowhere").read_trials() == []


def test_resume_takes_no_other_settings(invoke, short_run: Path, tmp_path: Path) -> None:
    both = invoke(*["learn", str(OVERHAND), "--resume", str(short_run)])
    assert both.exit_code == 2 and "give no SCENARIO" in both.stderr
    seed = invoke(*["learn", "--resume", str(short_run), "--seed", "3"])
    assert seed.exit_code == 2 and "--resume RUN_DIR runs on as" in seed.stderr
    empty = invoke(*["learn", "--resume", str(tmp_path)])
    assert empty.exit_code == 2
    assert empty.stderr.strip() == (f"{tmp_path / 'config.json'}:1:1: not found: give a run "
                                    "folder written by `brachi learn`")
    neither = invoke(*["learn"])
    assert neither.exit_code == 2 and "give a SCENARIO file, or --resume RUN_DIR" in neither.stderr
