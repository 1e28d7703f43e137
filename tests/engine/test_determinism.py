"""One seed drives all randomness: the same inputs and seed give the same result.json (timings
aside), in this process or another; a different seed gives different noisy measurements."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from brachi.config import load_scenario
from brachi.jobs import learn_run

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
# noisy markers, and few enough steps to keep the test short
OVERRIDES = ["tracker.noise=0.002", "learning.max_steps=2"]
TIMINGS = {"wall_time", "trial_wall", "wall", "elapsed", "started", "finished"}  # wall clock

LEARN = """
import sys
from pathlib import Path
from brachi.config import load_scenario
from brachi.jobs import learn_run
scenario, tree = load_scenario(sys.argv[1], sys.argv[3:])
learn_run(Path(sys.argv[2]), scenario, tree)
"""


def without_timings(value: Any) -> Any:
    """``value`` with every wall-clock entry removed, at any depth."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def run(out: Path, *overrides: str) -> dict:
    scenario, tree = load_scenario(OVERHAND, [*OVERRIDES, *overrides])
    learn_run(out, scenario, tree)
    return json.loads((out / "result.json").read_text())


def performances(result: dict) -> list[float]:
    return [v for trial in result["trials"] for v in trial["performance"].values()]


@pytest.fixture(scope="module")
def seed0(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """One learn run with seed 0: its folder and result.json."""
    out = tmp_path_factory.mktemp("seed0") / "run"
    return out, run(out)


def test_same_seed_same_result(seed0: tuple[Path, dict], tmp_path: Path) -> None:
    folder, first = seed0
    second = run(tmp_path / "b")
    assert first["trials"], "the run made no trials"
    assert all(math.isfinite(v) for v in performances(first))
    assert without_timings(first) == without_timings(second)
    for name in ("learned.yaml", "trials.jsonl"):
        assert (folder / name).read_text() == (tmp_path / "b" / name).read_text()


def test_another_seed_other_noise(seed0: tuple[Path, dict], tmp_path: Path) -> None:
    first, other = seed0[1], run(tmp_path / "b", "seed=1")
    assert first["seed"] == 0 and other["seed"] == 1
    a, b = performances(first)[:6], performances(other)[:6]  # the first trial: same motion
    assert first["trials"][0]["coefficients"] == other["trials"][0]["coefficients"]
    assert a != b
    assert max(abs(x - y) for x, y in zip(a, b, strict=True)) < 0.05  # noise of 2 mm


@pytest.mark.slow
def test_same_result_in_another_process(seed0: tuple[Path, dict], tmp_path: Path) -> None:
    """Another interpreter, with another hash seed: nothing may depend on set or dict order
    that varies between processes."""
    here = seed0[1]
    env = {**os.environ, "PYTHONHASHSEED": "12345", "PYTHONPATH": str(ROOT)}  # this checkout
    subprocess.run([sys.executable, "-c", LEARN, str(OVERHAND), str(tmp_path / "there"),
                    *OVERRIDES], check=True, env=env, cwd=tmp_path, capture_output=True)
    there = json.loads((tmp_path / "there" / "result.json").read_text())
    assert without_timings(here) == without_timings(there)
