"""Interrupted anywhere, resumed identically: kill -9, SIGTERM or Ctrl-C in the first move,
in a later move or in the report leaves a folder that `brachi learn --resume` finishes to the
files of a run never interrupted; a folder of another run's trials is refused, saying whose."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHORT = ["continuous", "--set", "continuous.moves=3", "--set", "ladder.count=4"]
VOLATILE = {"wall_time", "trial_wall", "meta", "duration_s", "elapsed"}
PAGE_VOLATILE = (r"\d{4}-\d\d-\d\d[T ][\d:.+]+", r"[\d.]+ s wall", r"wall time [\d.]+ s",
                 r"(?<=wall time of learning)(</th><td>| \| )[\d.]+ s",
                 r"(?<=git revision)(</th><td>| \| )[^<|]*",
                 r"(?<=uncommitted changes)(</th><td>| \| )[^<|]*")


def brachi(*args: str, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(ROOT)}  # this checkout
    return subprocess.Popen([sys.executable, "-m", "brachi", *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _scrub(value: object) -> object:
    if isinstance(value, dict):
        return {k: _scrub(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [_scrub(v) for v in value]
    return value


def files(run: Path) -> dict[str, object]:
    """Every file of a run folder: JSON without its wall times and dates, text as it is
    (the pages without the lines that name the folder, the date or wall times)."""
    out: dict[str, object] = {}
    for path in sorted(p for p in run.rglob("*") if p.is_file()):
        name = str(path.relative_to(run))
        if path.suffix == ".json":
            out[name] = _scrub(json.loads(path.read_text()))
        elif path.suffix == ".jsonl":
            out[name] = [_scrub(json.loads(line)) for line in path.read_text().splitlines()]
        elif path.suffix in (".html", ".md"):
            text = path.read_text().replace(str(run.parent), "")
            for pattern in PAGE_VOLATILE:
                text = re.sub(pattern, "", text)
            out[name] = text
        else:
            out[name] = path.read_bytes()
    return out


def wait_for(proc: subprocess.Popen, ready: Callable[[], bool], what: str) -> None:
    deadline = time.monotonic() + 300
    while not ready():
        assert proc.poll() is None, f"the run ended before {what}: {proc.communicate()}"
        assert time.monotonic() < deadline, f"no {what} in 300 s"
        time.sleep(0.01)


def lines(path: Path) -> int:
    return len(path.read_text().splitlines()) if path.exists() else 0


def resumed_to_the_end(run: Path, cwd: Path) -> None:
    again = brachi("learn", "--resume", str(run), cwd=cwd)
    out, err = again.communicate(timeout=600)
    assert again.returncode == 0, err
    assert "Traceback" not in err


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three moves of continuous.yaml, learned with the report and never interrupted."""
    cwd = tmp_path_factory.mktemp("reference")
    proc = brachi("learn", *SHORT, "--out", "run", cwd=cwd)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    assert lines(cwd / "run" / "moves.jsonl") >= 4  # the later moves took a few trials
    return cwd / "run"


PHASES = {  # where the run is stopped -> how we know it is there
    "first move": lambda run: lines(run / "trials.jsonl") >= 3,
    "a later move": lambda run: lines(run / "moves.jsonl") >= 3,
    "the report": lambda run: (run / "figures").is_dir(),
}


@pytest.mark.slow
@pytest.mark.parametrize(("phase", "signum"), [
    ("first move", signal.SIGKILL), ("a later move", signal.SIGKILL),
    ("a later move", signal.SIGTERM), ("the report", signal.SIGINT),
    ("the report", signal.SIGKILL)])
def test_a_run_stopped_anywhere_resumes_to_the_same_files(reference: Path, tmp_path: Path,
                                                          phase: str, signum: int) -> None:
    proc = brachi("learn", *SHORT, "--out", "run", cwd=tmp_path)
    run = tmp_path / "run"
    wait_for(proc, lambda: PHASES[phase](run), phase)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    if signum == signal.SIGKILL:
        assert proc.returncode == -signal.SIGKILL
    else:  # stopped by the command itself: a line on what was kept, no traceback
        assert proc.returncode == 128 + signum, err
        assert f"`brachi learn --resume {Path('run')}` goes on from there" in err, err
        assert "Traceback" not in err
        assert not any(p.name.endswith(".tmp") for p in run.rglob("*"))  # no half file
    resumed_to_the_end(run, tmp_path)
    assert files(run) == files(reference)


def test_trials_of_another_run_are_refused_saying_whose(invoke, learned_run: Path,
                                                        tmp_path: Path) -> None:
    sidehand = tmp_path / "sidehand"
    assert invoke("learn", "sidehand", "--max-steps", "1", "--no-report", "--out",
                  sidehand).exit_code in (0, 1)
    run = tmp_path / "run"
    shutil.copytree(learned_run, run)
    (run / "result.json").unlink()  # killed before its end
    shutil.copy(sidehand / "trials.jsonl", run / "trials.jsonl")  # but its trials are not its
    before = (run / "trials.jsonl").read_bytes()
    result = invoke("learn", "--resume", run)
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith(f"{run / 'trials.jsonl'}:1:1: fingerprint: trial 0 was "
                                    "recorded by a run of scenario 'sidehand' (sidehand/")
    assert "not of this run's 'overhand' (overhand/" in result.stderr
    assert (run / "trials.jsonl").read_bytes() == before


def test_a_result_of_another_configuration_is_refused(invoke, learned_run: Path,
                                                      tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(learned_run, run)
    doc = json.loads((run / "result.json").read_text())
    doc["fingerprint"] = "overhand/0123456789abcdef"
    (run / "result.json").write_text(json.dumps(doc))
    result = invoke("report", run)
    assert result.exit_code == 2, result.output
    assert ("fingerprint: result.json was recorded by another configuration of scenario "
            "'overhand' (overhand/0123456789abcdef") in result.stderr
