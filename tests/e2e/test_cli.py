"""The ``brachi`` command and ``brachi.load``, through their public faces only."""

from __future__ import annotations

import importlib.metadata
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

import brachi

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SHIPPED = sorted([*ROOT.glob("behaviours/*.yaml"), *ROOT.glob("scenarios/*.yaml"),
                  *ROOT.glob("scenarios/sweeps/*.yaml")])
LOCOMOTION = ["leg stretch", "body rotation 2", "body lift", "arm reaching"]
INDICES = ["d_hand", "x_hand", "g_cog", "theta_body", "theta_shld", "x_neck"]
# the physics the results depend on, named beside brachi's own version
VERSION = (f"brachi {brachi.__version__} (MuJoCo {mujoco.__version__}, dm_control "
           f"{importlib.metadata.version('dm-control')})")




def bad_scenario(tmp_path: Path) -> Path:
    """A scenario with two mistakes: lines 3 and 6."""
    path = tmp_path / "bad.yaml"
    path.write_text(
        "name: bad\n"
        f"behaviour: {ROOT / 'behaviours' / 'overhand.yaml'}\n"
        "indices: {d_hand: {kind: min_distance, of: hand_l, target: 0, tolerance: 0.1}}\n"
        "learning:\n"
        "  coefficients: [r3]\n"
        "  max_steps: zero\n"
        "wrong_key: 1\n"
    )
    return path


# --------------------------------------------------------------------------- help, version


@pytest.mark.parametrize("command", [[], ["learn"], ["trial"], ["check"], ["tree"], ["model"]])
def test_every_help_shows_an_example(invoke, command: list[str]) -> None:
    result = invoke(*command, "--help")
    assert result.exit_code == 0, result.output
    assert "Example: brachi" in result.output


def test_version(invoke) -> None:
    result = invoke("--version")
    assert result.exit_code == 0, result.output
    assert result.stdout.strip() == VERSION


# --------------------------------------------------------------------------- check


def test_check_accepts_every_shipped_file(invoke) -> None:
    assert SHIPPED, "no shipped YAML files found"
    result = invoke("check", *SHIPPED)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [f"ok {p}" for p in SHIPPED]


def test_check_reads_a_sweep_file_as_a_sweep(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: x\nscenario: {ROOT / 'scenarios' / 'overhand.yaml'}\naxes:\n"
                     "  ladder.spacng: [0.3]\n")
    result = invoke("check", sweep)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{sweep}:4:3: axes.ladder.spacng: no such key 'spacng'")
    assert "Traceback" not in result.output


def test_check_reports_bad_file_at_its_lines_without_traceback(invoke, tmp_path: Path) -> None:
    bad = bad_scenario(tmp_path)
    good = ROOT / "behaviours" / "overhand.yaml"
    result = invoke("check", bad, good)
    assert result.exit_code == 2, result.output
    assert result.stdout.splitlines() == [f"ok {good}"]  # results on stdout
    errors = result.stderr.splitlines()  # diagnostics on stderr
    assert [e.split(": ", 2)[:2] for e in errors] == [
        [f"{bad}:6:14", "learning.max_steps"],
        [f"{bad}:7:1", "wrong_key"],
    ]
    assert "'zero'" in errors[0] and "'wrong_key'" in errors[1]
    assert "Traceback" not in result.output
    assert isinstance(result.exception, SystemExit)


def test_check_reports_yaml_syntax_and_missing_files(invoke, tmp_path: Path) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n")
    result = invoke("check", broken, tmp_path / "missing.yaml")
    assert result.exit_code == 2, result.output
    assert re.search(rf"^{re.escape(str(broken))}:\d+:\d+: ", result.stderr, re.M)
    assert f"{tmp_path / 'missing.yaml'}:1:1: no such file" in result.stderr
    assert "Traceback" not in result.output


@pytest.mark.parametrize("command", ["learn", "trial", "tree", "model"])
def test_every_command_reports_config_errors_with_exit_2(invoke,
                                                         tmp_path: Path, command: str) -> None:
    extra = ["--xml", os.fspath(tmp_path / "out.xml")] if command == "model" else []
    result = invoke(command, bad_scenario(tmp_path), *extra)
    assert result.exit_code == 2, result.output
    assert re.search(r"bad\.yaml:6:14: learning\.max_steps: ", result.stderr)
    assert "Traceback" not in result.output


def test_bad_override_is_reported_at_its_position(invoke) -> None:
    result = invoke("trial", OVERHAND, "--set", "ladder.spacing=0.5", "--set", "ladder.spcing=1")
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("--set:2:8: ladder.spcing: ")
    assert "spcing" in result.stderr.split(": ", 2)[2]


# --------------------------------------------------------------------------- tree


def test_tree_names_the_locomotion_behaviours(invoke) -> None:
    result = invoke("tree", OVERHAND)
    assert result.exit_code == 0, result.output
    for name in ["preliminary swing", "locomotion", "leg swing", *LOCOMOTION]:
        assert name in result.stdout
    assert "window [4.88, 6.88) s" in result.stdout
    assert "hip_pitch -> hip_pitch_l, hip_pitch_r" in result.stdout
    assert "learns (bold): r1, r3, r4, r5, r6, t3" in result.stdout


def test_tree_of_a_behaviour_file(invoke) -> None:
    result = invoke("tree", ROOT / "behaviours" / "overhand.yaml")
    assert result.exit_code == 0, result.output
    assert all(name in result.stdout for name in LOCOMOTION)
    assert "t (s)" in result.stdout and "timing t3" in result.stdout


# --------------------------------------------------------------------------- model


def test_model_writes_a_loadable_xml(invoke, tmp_path: Path) -> None:
    out = tmp_path / "sub" / "overhand.xml"
    result = invoke("model", OVERHAND, "--xml", out)
    assert result.exit_code == 0, result.output
    model = mujoco.MjModel.from_xml_path(os.fspath(out))
    assert model.nu == 20
    assert "actuators: 20" in result.stdout
    mass = float(re.search(r"total mass: ([\d.]+) kg", result.stdout)[1])
    height = float(re.search(r"standing height: ([\d.]+) m", result.stdout)[1])
    assert 15.0 < mass < 25.0  # the paper: about 20 kg
    assert 0.9 < height < 1.2  # the paper: about 1 m tall


def test_model_applies_overrides(invoke, tmp_path: Path) -> None:
    result = invoke("model", OVERHAND, "--xml", tmp_path / "m.xml", "--set",
                    "robot.mass_scale=2.0")
    assert result.exit_code == 0, result.output
    plain = invoke("model", OVERHAND, "--xml", tmp_path / "p.xml")
    mass = [float(re.search(r"total mass: ([\d.]+)", r.stdout)[1]) for r in (result, plain)]
    assert mass[0] == pytest.approx(2 * mass[1], rel=1e-3)


# --------------------------------------------------------------------------- trial


def test_trial_prints_indices_and_catch(invoke) -> None:
    result = invoke("trial", OVERHAND)
    assert result.exit_code == 0, result.output
    for name in INDICES:
        assert name in result.stdout
    assert re.search(r"caught: (yes at [\d.]+ s|no), held: (yes|no), bar to bar: ", result.stdout)


def test_trial_json_runs_learned_coefficients(invoke, tmp_path: Path) -> None:
    learned = tmp_path / "learned.yaml"
    learned.write_text("scenario: overhand\ncoefficients: {r3: 0.9, t4: 1.1}\n")
    result = invoke("trial", OVERHAND, "--coefficients", learned, "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["coefficients"]["r3"] == 0.9 and summary["coefficients"]["t4"] == 1.1
    assert summary["coefficients"]["r4"] == 1.0
    assert list(summary["performance"]) == INDICES
    assert {"error", "caught", "held", "bar_to_bar", "peak_torque"} <= set(summary)


def test_trial_rejects_bad_coefficients_file(invoke, tmp_path: Path) -> None:
    learned = tmp_path / "learned.yaml"
    learned.write_text("coefficients:\n  r3: fast\n  r99: 1.0\n")
    result = invoke("trial", OVERHAND, "--coefficients", learned)
    assert result.exit_code == 2, result.output
    assert result.stderr.splitlines() == [
        f"{learned}:2:7: coefficients.r3: must be a number, got 'fast'",
        f"{learned}:3:3: coefficients.r99: no behaviour names coefficient 'r99'",
    ]


# --------------------------------------------------------------------------- learn


@pytest.mark.slow  # a learn step with its whole report: renders and figures
def test_learn_one_step_writes_results(invoke,
                                       tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = invoke("learn", OVERHAND, "--max-steps", "1", "--seed", "7")
    assert result.exit_code in (0, 1), result.output
    runs = list((tmp_path / "runs").iterdir())
    assert len(runs) == 1 and re.fullmatch(r"overhand-\d{8}-\d{6}", runs[0].name)
    run = runs[0]
    doc = json.loads((run / "result.json").read_text())
    assert {"success", "steps", "n_trials", "coefficients", "trials"} <= set(doc)
    assert doc["seed"] == 7 and doc["steps"] == 1 and doc["n_trials"] == 1
    assert result.exit_code == (0 if doc["success"] else 1)
    assert list(doc["coefficients"]) == ["r1", "r3", "r4", "r5", "r6", "t3"]
    for trial in doc["trials"]:
        keys = {"step", "coefficients", "performance", "error", "caught", "bar_to_bar",
                "peak_torque"}
        assert keys <= set(trial)
    lines = (run / "trials.jsonl").read_text().splitlines()
    assert len(lines) == doc["n_trials"]
    learned = yaml.safe_load((run / "learned.yaml").read_text())
    assert learned["coefficients"] == doc["coefficients"]
    assert "step 1 trial   0" in result.stderr  # progress on stderr
    assert f"run folder {Path('runs') / run.name}" in result.stdout

    again = invoke("learn", OVERHAND, "--max-steps", "1", "--out", run)
    assert again.exit_code == 2, again.output
    assert "not empty" in again.stderr


def test_learn_rejects_out_of_range_options(invoke) -> None:
    assert invoke("learn", OVERHAND, "--max-steps", "0").exit_code == 2
    assert invoke("learn", OVERHAND, "--seed", "-1").exit_code == 2


# --------------------------------------------------------------------------- brachi.load


def test_load_returns_an_environment_that_holds_its_posture() -> None:
    env = brachi.load(OVERHAND)
    assert env.action_spec().shape == (20,)
    first = env.reset()
    assert first.first()
    posture = env.physics.data.ctrl.copy()
    for _ in range(5):
        step = env.step(posture)
    assert step.mid()
    assert env.physics.data.time == pytest.approx(5 * 0.002)
    assert np.all(np.isfinite(env.physics.data.qpos))


def test_load_applies_overrides() -> None:
    env = brachi.load(OVERHAND, ["trial.timestep=0.001"])
    env.reset()
    env.step(env.physics.data.ctrl.copy())
    assert env.physics.data.time == pytest.approx(0.001)


def test_load_raises_config_error(tmp_path: Path) -> None:
    from brachi.config import ConfigError

    with pytest.raises(ConfigError, match=r"bad\.yaml:6:14"):
        brachi.load(bad_scenario(tmp_path))


def _python(code: str, **env: str) -> str:
    base = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MUJOCO_GL")}
    out = subprocess.run([sys.executable, "-c", code], env={**base, **env}, check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def test_import_is_cheap_and_headless_defaults_to_egl() -> None:
    code = ("import os, sys, brachi; "
            "print('mujoco' in sys.modules, 'dm_control' in sys.modules, "
            "os.environ.get('MUJOCO_GL'))")
    assert _python(code) == "False False egl"
    assert _python(code, DISPLAY=":0") == "False False None"
    assert _python(code, MUJOCO_GL="osmesa") == "False False osmesa"


def test_python_dash_m() -> None:
    out = subprocess.run([sys.executable, "-m", "brachi", "--version"], check=True,
                         capture_output=True, text=True)
    assert out.stdout.strip() == VERSION


def test_the_command_ends_at_once_but_a_profiler_still_writes_its_results(tmp_path) -> None:
    # `python -m brachi` skips the interpreter's teardown; a profiler watching the run writes
    # its file as the interpreter ends, so with one the command ends as usual
    out = subprocess.run([sys.executable, "-m", "brachi", "check", "--help"],
                         capture_output=True, text=True, check=False)
    assert out.returncode == 0 and "Usage" in out.stdout
    stats = tmp_path / "brachi.prof"
    done = subprocess.run([sys.executable, "-m", "cProfile", "-o", str(stats), "-m", "brachi",
                           "--version"], capture_output=True, text=True, check=False)
    assert done.returncode == 0 and done.stdout.strip() == VERSION
    assert stats.stat().st_size > 0
