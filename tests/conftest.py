"""Test session set-up: pick the headless GL backend before anything imports MuJoCo."""

import os

if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"  # brachi's own default on a machine with no display

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def learned_overhand(learned_run: Path):
    """The shipped over-hand scenario learned once per test session (`learned_run`, read
    back): its `LearnResult`; `.coefficients` catch and hold the target bar."""
    import json

    from brachi.engine.trial import TrialResult
    from brachi.learning.session import LearnResult

    doc = json.loads((learned_run / "result.json").read_text(encoding="utf-8"))
    current = [t for t in doc["trials"] if t["role"] == "current"]
    return LearnResult(
        success=doc["success"], steps=doc["steps"], n_trials=doc["n_trials"],
        coefficients=doc["coefficients"], trials=doc["trials"], message=doc["message"],
        notes=doc["notes"], wall_time=doc["wall_time"], learner=doc["learner"],
        first_success=doc["first_success"],
        best=TrialResult.from_summary(current[-1]) if current else None)


@pytest.fixture(scope="session")
def invoke():
    """The brachi command, run in-process: ``invoke("learn", path, "--max-steps", "1")`` gives
    click's Result (exit_code, stdout, stderr, output). Paths may be given as Path."""
    from typer.testing import CliRunner

    from brachi.cli import app

    runner = CliRunner()

    def run(*args: str | os.PathLike[str], **kwargs):
        return runner.invoke(app, [os.fspath(a) for a in args], **kwargs)

    return run


@pytest.fixture(scope="session")
def learned_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The shipped over-hand scenario learned once per test session by
    `brachi.jobs.learn_job`, without a report: its run folder (config.json,
    resolved_config.json, trials.jsonl, result.json, learned.yaml). Copy it before changing
    anything in it."""
    from brachi.jobs import LearnJob, learn_job

    out = tmp_path_factory.mktemp("learned") / "overhand"
    done = learn_job(LearnJob(ROOT / "scenarios" / "overhand.yaml", out=out, report=False))
    assert done.success, done.result.message
    return out
