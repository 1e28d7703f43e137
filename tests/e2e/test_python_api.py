"""brachi from Python, no CliRunner: a learn job, its report and its replay (`brachi.jobs`)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from brachi.jobs import JobError, LearnJob, learn_job, make_report, replay_job
from brachi.runs import RunFolder, RunFolderError, write_atomic
from brachi.runs.names import LEARNED, RESOLVED, RESULT, SETTINGS, TRIALS

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


def test_a_learn_job_writes_every_file_of_its_run_folder(learned_run: Path) -> None:
    for name in (SETTINGS, RESOLVED, TRIALS, RESULT, LEARNED):
        assert (learned_run / name).is_file(), name
    config = RunFolder(learned_run).read_settings()
    assert config.scenario_file == str(OVERHAND) and config.learner == "damped"
    doc = RunFolder(learned_run).read_result()
    assert doc["success"] and doc["meta"]["config_file"] == RESOLVED
    assert not (learned_run / "report.html").exists()  # report=False


def test_make_report_and_replay_job_take_a_learn_jobs_folder(learned_run: Path,
                                                             tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(learned_run, run)
    built = make_report(run)
    assert built.html == run / "report.html" and built.html.is_file()
    assert "states" in " ".join(built.skipped.values())  # no states/: learned without report
    done = replay_job(run, video=False)
    assert done.out == run / "replay" and done.moves >= 1
    saved = json.loads((run / "replay" / "replay.json").read_text())
    assert saved == json.loads(json.dumps(done.doc))
    assert saved["moves_completed"] == done.result.moves_completed


def test_make_report_takes_a_folder_of_learn_alone(learned_run: Path, tmp_path: Path) -> None:
    """What `brachi.jobs.learn_run(out, scenario, tree)` writes: no config.json, no
    meta in result.json."""
    run = tmp_path / "plain"
    shutil.copytree(learned_run, run)
    (run / SETTINGS).unlink()
    doc = json.loads((run / RESULT).read_text())
    del doc["meta"]
    (run / RESULT).write_text(json.dumps(doc, indent=2) + "\n")
    assert make_report(run).markdown.is_file()


def test_a_learn_job_refuses_what_does_not_go_together(tmp_path: Path) -> None:
    with pytest.raises(JobError, match="give a SCENARIO"):
        learn_job(LearnJob())
    with pytest.raises(JobError, match="--resume RUN_DIR runs on"):
        learn_job(LearnJob(OVERHAND, resume=tmp_path))
    full = tmp_path / "full"
    full.mkdir()
    (full / "x").write_text("")
    with pytest.raises(RunFolderError, match="not empty"):
        learn_job(LearnJob(OVERHAND, out=full))


def test_write_atomic_leaves_no_temporary_file(tmp_path: Path) -> None:
    write_atomic(tmp_path / "a.txt", "text")
    write_atomic(tmp_path / "b.bin", b"\x00\x01")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin"]
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"


def test_replay_job_takes_a_folder_of_learn_alone(learned_run: Path, tmp_path: Path) -> None:
    """No config.json: the scenario comes from resolved_config.json (--bars applies)."""
    run = tmp_path / "plain"
    shutil.copytree(learned_run, run)
    (run / SETTINGS).unlink()
    done = replay_job(run, bars=3, video=False)
    assert done.doc["scenario"] == "overhand" and (run / "replay" / "replay.json").is_file()
    assert done.moves == 3 - 1 - RunFolder(run).read_resolved_config()[0].ladder.start
