"""Ladder files: `brachi ladder random` writes one, `brachi learn --ladder` learns on one."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brachi.config import load_ladder, load_scenario
from brachi.config.random_ladder import random_ladder

ROOT = Path(__file__).resolve().parents[2]
IRREGULAR = ROOT / "scenarios" / "irregular.yaml"


def test_the_random_ladder_command_writes_the_seeded_ladder(invoke, tmp_path: Path) -> None:
    out = tmp_path / "ladder.yaml"
    done = invoke("ladder", "random", "--seed", "4", "--bars", "7", "--gaps", "0.32:0.48",
                  "--rise", "0.05", "--out", out)
    assert done.exit_code == 0, done.output
    assert load_ladder(out) == random_ladder(4, bars=7, gaps=(0.32, 0.48), rise=0.05)
    assert invoke("check", out).exit_code == 0
    printed = invoke("ladder", "random", "--seed", "4", "--bars", "7", "--gaps", "0.32:0.48",
                     "--rise", "0.05")
    assert printed.exit_code == 0 and printed.stdout == out.read_text()


def test_the_random_ladder_command_overwrites_nothing(invoke, tmp_path: Path) -> None:
    out = tmp_path / "ladder.yaml"
    out.write_text("mine\n")
    done = invoke("ladder", "random", "--seed", "1", "--out", out)
    assert done.exit_code == 2 and f"{out}:1:1: exists" in done.stderr
    assert out.read_text() == "mine\n"


def test_bad_random_ladder_arguments_are_clear_errors(invoke, tmp_path: Path) -> None:
    done = invoke("ladder", "random", "--seed", "1", "--gaps", "0.50:0.30", "--out",
                  tmp_path / "l.yaml")
    assert done.exit_code == 2 and done.stderr.startswith("--gaps:1:1: gaps:")
    assert "Traceback" not in done.output and not (tmp_path / "l.yaml").exists()
    assert invoke("ladder", "random", "--seed", "1", "--height", "1.21").exit_code == 2
    assert invoke("ladder", "random", "--seed", "-1").exit_code == 2


def test_a_scenario_on_a_ladder_file_learns_every_move_of_it(tmp_path: Path) -> None:
    ladder = tmp_path / "ladder.yaml"
    ladder.write_text("ladder:\n  bars: [{y: 0, z: 2}, {y: 0.35, z: 2.04}, {y: 0.8, z: 2}]\n"
                      "  start: 0\n  target: 1\n")
    scenario, _ = load_scenario(IRREGULAR, ladder=ladder)
    assert scenario.ladder == load_ladder(ladder)
    assert scenario.continuous.moves == 2
    again, _ = load_scenario(IRREGULAR, ["continuous.moves=1"], ladder=ladder)
    assert again.continuous.moves == 1  # --set applies after the ladder


def test_a_bad_ladder_file_is_blamed_at_its_place(invoke, tmp_path: Path) -> None:
    ladder = tmp_path / "ladder.yaml"
    ladder.write_text("ladder:\n  bars:\n    - {y: 0, z: 2}\n    - {y: 0.1, z: 2}\n")
    done = invoke("learn", IRREGULAR, "--ladder", ladder, "--out", tmp_path / "run")
    assert done.exit_code == 2, done.output
    assert done.stderr.startswith(f"{ladder}:4:") and "gap from bar 0" in done.stderr
    assert not (tmp_path / "run").exists()
    done = invoke("learn", IRREGULAR, "--ladder", tmp_path / "none.yaml")
    assert done.exit_code == 2 and "no such file" in done.stderr


def test_a_ladder_run_records_its_ladder_and_resumes_on_it(invoke, tmp_path: Path) -> None:
    ladder = tmp_path / "ladder.yaml"
    ladder.write_text("ladder:\n  bars: [{y: 0, z: 2}, {y: 0.4, z: 2}]\n")
    run = tmp_path / "run"
    done = invoke("learn", ROOT / "scenarios" / "overhand.yaml", "--ladder", ladder,
                  "--max-trials", "1", "--no-report", "--out", run)
    assert done.exit_code in (0, 1), done.output
    settings = json.loads((run / "config.json").read_text())
    assert settings["ladder_file"] == str(ladder.resolve())
    refused = invoke("learn", "--resume", run, "--ladder", ladder)
    assert refused.exit_code == 2 and "--ladder" in refused.stderr
    ladder.write_text("ladder:\n  bars: [{y: 0, z: 2}, {y: 0.45, z: 2}]\n")
    changed = invoke("learn", "--resume", run)  # another ladder: not this run's
    assert changed.exit_code == 2 and "resolved_config.json" in changed.stderr


def _envelope_rows(out: Path) -> list[dict]:
    doc = json.loads((out / "envelope.json").read_text())
    return [{k: v for k, v in row.items() if k != "wall_s"}
            for row in [*doc["grid"]["cells"], *doc["ladders"]["ladders"]]]


@pytest.mark.slow
def test_an_envelope_study_stopped_resumes_to_the_same_rows(tmp_path: Path) -> None:
    env = {**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-m", "brachi", "envelope", str(IRREGULAR), "--gaps",
               "0.36,0.40,0.44", "--rises", "0", "--ladders", "1", "--bars", "3",
               "--workers", "1"]
    whole = subprocess.run([*command, "--out", str(tmp_path / "whole")], env=env,
                           capture_output=True, text=True, timeout=600)
    assert whole.returncode in (0, 1), whole.stderr
    out = tmp_path / "cut"
    proc = subprocess.Popen([*command, "--out", str(out)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not (out / "envelope.jsonl").exists() or not (out / "envelope.jsonl").read_text():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "--resume" in err and "Traceback" not in err
    refused = subprocess.run(command + ["--out", str(out)], env=env, capture_output=True,
                             text=True, timeout=120)
    assert refused.returncode == 2 and "add --resume" in refused.stderr
    other = subprocess.run([*command[:-2], "--workers", "1", "--seeds", "2", "--out", str(out),
                            "--resume"], env=env, capture_output=True, text=True, timeout=120)
    assert other.returncode == 2 and "other settings" in other.stderr
    again = subprocess.run([*command, "--out", str(out), "--resume"], env=env,
                           capture_output=True, text=True, timeout=600)
    assert again.returncode in (0, 1), again.stderr
    assert _envelope_rows(out) == _envelope_rows(tmp_path / "whole")
