"""Robustness sweeps: cells, executors that agree, resume, clear errors."""

import csv
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brachi.config import ConfigError
from brachi.config.sweep import cells, load_sweep

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "scenarios" / "sweeps" / "overhand-robustness.yaml"

SMALL = f"""name: small
scenario: {ROOT / "scenarios" / "overhand.yaml"}
axes:
  ladder.spacing: [0.36, 0.40]
  robot.mass_scale: [1.0]
learners: [newton]
seeds: 1
"""


def rows_without_timing(path: Path) -> list[dict]:
    rows = list(csv.DictReader(path.open()))
    for row in rows:
        row.pop("wall_s")
    return rows


def test_shipped_sweep_has_enough_cells() -> None:
    spec, base = load_sweep(SHIPPED)
    assert len(cells(spec)) >= 24
    assert base.is_file()
    assert len({c.seed for c in cells(spec)}) == len(cells(spec))  # every cell its own seed


@pytest.mark.slow
def test_local_and_ray_executors_give_identical_rows(invoke, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    sweep = tmp_path / "small.yaml"
    sweep.write_text(SMALL)
    for executor in ("local", "ray"):
        result = invoke(*["sweep", str(sweep), "--out", str(tmp_path / executor),
                                     "--executor", executor])
        assert result.exit_code == 0, result.output
    local = rows_without_timing(tmp_path / "local" / "sweep.csv")
    assert len(local) == 2 and local == rows_without_timing(tmp_path / "ray" / "sweep.csv")
    doc = json.loads((tmp_path / "local" / "sweep.json").read_text())
    assert {"overrides", "learner", "seed", "success", "steps", "trials", "wall_s"} <= set(
        doc["cells"][0])


@pytest.mark.slow
def test_a_killed_sweep_resumes_skipping_finished_cells(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(SMALL.replace("seeds: 1", "seeds: 2"))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "brachi", "sweep", str(sweep), "--out",
                             str(out), "--workers", "1"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    log = out / "sweep.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and not (log.exists() and log.read_text().count("\n") >= 1):
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
    assert 1 <= len(before) < 4, "the kill should land mid-sweep"
    result = invoke(*["sweep", str(sweep), "--out", str(out), "--resume",
                                      "--workers", "1"])
    assert result.exit_code == 0, result.output
    after = [json.loads(line) for line in log.read_text().splitlines()]
    assert len(after) == 4  # the finished cells were not run again
    assert after[: len(before)] == before
    assert len(rows_without_timing(out / "sweep.csv")) == 4


def test_an_existing_sweep_folder_needs_resume(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(SMALL)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "sweep.jsonl").write_text("")
    result = invoke(*["sweep", str(sweep), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "--resume" in result.output


def test_an_axis_that_is_not_a_scenario_key_is_a_clear_error(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "bad.yaml"
    sweep.write_text(SMALL.replace("  robot.mass_scale: [1.0]", "  robot.mass: [1.0]"))
    with pytest.raises(ConfigError) as err:
        load_sweep(sweep)
    assert str(err.value).startswith(f"{sweep}:5:3: axes.robot.mass: no such key 'mass'")
    result = invoke(*["sweep", str(sweep)])
    assert result.exit_code == 2
    assert "axes.robot.mass" in result.output and "Traceback" not in result.output


def test_the_success_map_keeps_each_learner_to_its_own_rows(tmp_path: Path) -> None:
    from brachi.studies.sweep import learner_grid, success_map

    def row(learner: str, spacing: float, success: bool, trials: int) -> dict:
        return {"learner": learner, "overrides": {"ladder.spacing": spacing,
                                                  "robot.mass_scale": 1.0},
                "success": success, "trials": trials}

    rows = [row("newton", 0.36, True, 13), row("newton", 0.36, False, 25),
            row("newton", 0.40, False, 25), row("jacobian", 0.36, True, 7),
            row("jacobian", 0.40, True, 9)]
    grid = ("ladder.spacing", [0.36, 0.40]), ("robot.mass_scale", [1.0])
    rate, med = learner_grid(rows, "newton", *grid)
    assert rate.tolist() == [[0.5, 0.0]] and med[0, 0] == 13 and med[0, 1] != med[0, 1]
    rate, med = learner_grid(rows, "jacobian", *grid)
    assert rate.tolist() == [[1.0, 1.0]] and med.tolist() == [[7, 9]]
    sweep = tmp_path / "small.yaml"
    sweep.write_text(SMALL.replace("learners: [newton]", "learners: [newton, jacobian]"))
    spec, _ = load_sweep(sweep)
    assert success_map(spec, rows, tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 0
