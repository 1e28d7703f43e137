"""`benchmarks/rl.py`: without the RL extra it says how to get it; with it, the smoke study
runs, is killed, runs again and goes on from its checkpoints, and reports beside a `brachi
compare` run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RL = ROOT / "benchmarks" / "rl.py"
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONWARNINGS": "ignore"}


def test_without_the_extra_it_says_how_to_get_it() -> None:
    code = ("import sys; sys.modules['torch'] = None; sys.path.insert(0, 'benchmarks'); "
            "import rl; sys.exit(rl.main(['--smoke']))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, env=ENV, timeout=60)
    assert out.returncode == 3, out.stderr
    assert "benchmarks/rl.py needs the RL extra: pip install -e '.[rl]'" in out.stderr


def test_bad_options_are_refused() -> None:
    for args, message in ((["--budgets", "100,10"], "--budgets must be increasing"),
                          (["--runs", "dqn/setpoints"], "--runs: unknown"),
                          (["--seeds", "0"], "--seeds must be at least 1")):
        out = subprocess.run([sys.executable, str(RL), *args], capture_output=True,
                             text=True, env=ENV, timeout=60)
        assert out.returncode == 2 and message in out.stderr, out.stderr


@pytest.mark.slow
def test_the_smoke_study_is_killed_goes_on_and_reports(tmp_path: Path, invoke) -> None:
    pytest.importorskip("stable_baselines3", reason="the RL extra is not installed: "
                        "pip install -e '.[rl]'")
    pytest.importorskip("torch", reason="the RL extra is not installed: pip install -e '.[rl]'")
    out, figures = tmp_path / "runs", tmp_path / "rl.json"
    command = [sys.executable, str(RL), "--smoke", "--out", str(out), "--json", str(figures)]
    first = out / "sac-residual-seed0" / "state.json"  # the first task (the slowest first)
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=ENV)
    deadline = time.monotonic() + 90
    while not (first.exists() and json.loads(first.read_text())["evaluations"]):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
        time.sleep(0.05)
    proc.kill()  # as soon as that run's first budget is evaluated
    proc.wait()
    kept = json.loads(first.read_text())["evaluations"][0]
    again = subprocess.run(command, capture_output=True, text=True, env=ENV, timeout=120)
    assert again.returncode == 0, again.stderr
    assert "budget 1: 3 runs to train" not in again.stdout  # the killed study's work kept
    doc = json.loads(figures.read_text())
    assert doc["study"]["budgets"] == [1, 2] and doc["study"]["tracker_noise"] == 0.002
    runs = {(r["algorithm"], r["mode"]): r for r in doc["runs"]}
    assert set(runs) == {("ppo", "setpoints"), ("ppo", "residual"), ("sac", "residual")}
    assert runs[("sac", "residual")]["evaluations"][0] == kept
    for run in runs.values():
        evaluations = run["evaluations"]
        assert [e["budget"] for e in evaluations] == [1, 2, "max"]
        assert [e["episodes"] for e in evaluations[:2]] == [1, 2]
        assert evaluations[2]["episodes"] >= 2 and run["max_train_s"] >= 2.0
        assert all(e["env_steps"] >= 200 * e["episodes"] and 0 <= e["success_rate"] <= 1
                   and e["eval_episodes"] == 1 for e in evaluations)
    # beside a brachi compare run of the paper's rule, in the same unit
    compare = tmp_path / "compare"
    done = invoke("compare", ROOT / "scenarios" / "overhand.yaml", "--learners", "newton",
                  "--seeds", "1", "--budget", "6", "--workers", "1", "--out", compare)
    assert done.exit_code == 0, done.output
    figure = tmp_path / "rl.png"
    report = subprocess.run([sys.executable, str(RL), "--report", str(figures), "--compare",
                             str(compare / "compare.json"), "--figure", str(figure)],
                            capture_output=True, text=True, env=ENV, timeout=60)
    assert report.returncode == 0, report.stderr
    rows = [line for line in report.stdout.splitlines() if line.startswith("| ")]
    assert [r.split(" | ")[0] for r in rows] == [
        "| method", "| PPO, set-points", "| PPO, residual", "| SAC, residual",
        "| the paper's rule (newton)"]
    assert figure.stat().st_size > 10_000
