"""Bad input on the later surfaces: later moves' records, the scenario's ladder across its
fields, the Python entries, files that are no files, and a file system that says no. Each
is a `PATH:LINE:COL: field: message` error (exit 2, or 1 for a failure of the machine), no
traceback, and nothing already written lost or left half-written."""

from __future__ import annotations

import errno
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import brachi
from brachi.config import ConfigError, load_scenario
from brachi.runs import RunFolder

ROOT = Path(__file__).resolve().parents[2]
PLACED = re.compile(r"^\S+:\d+:\d+: ")
SHORT = ["continuous", "--set", "continuous.moves=3", "--set", "ladder.count=4"]


@pytest.fixture(scope="module")
def moves_run(invoke, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three moves of continuous.yaml, learned (no report)."""
    out = tmp_path_factory.mktemp("moves") / "run"
    result = invoke("learn", *SHORT, "--out", out, "--no-report", "--workers", "1")
    assert result.exit_code == 0, result.output
    return out


def _copy(run: Path, tmp_path: Path) -> Path:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    return folder


def _refused(result, folder: Path, before: dict[str, bytes]) -> str:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = result.stderr.splitlines()
    assert lines and all(PLACED.match(line) for line in lines), result.stderr
    assert {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()} == before
    return result.stderr


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.mark.parametrize(("what", "edit", "message"), [
    ("a move without a coefficient", lambda m: m["coefficients"].pop("r1"),
     "moves.0.coefficients: no value of the learned coefficient 'r1'"),
    ("bars backwards", lambda m: m.update(from_bar=2, to_bar=1),
     "moves.0.from_bar: move 1 goes from bar 1 to bar 2 of the run's ladder, got 2 -> 1"),
    ("another hand", lambda m: m.update(free_hand="left"),
     "moves.0.free_hand: move 1 is the right hand's"),
    ("another gap", lambda m: m.update(gap=0.45),
     "moves.0.gap: bar 1 -> 2 of the run's ladder has gap 0.4 m"),
    ("moves out of order", lambda m: m.update(move=2),
     "moves.0.move: expected move 1"),
    ("learned but not held", lambda m: m.update(success=False),
     "moves.0.within_tolerance: a move within tolerance is one that was caught and held"),
])
def test_a_later_move_of_learned_yaml_that_is_not_the_runs_is_refused(
        invoke, moves_run: Path, tmp_path: Path, what: str, edit, message: str) -> None:
    folder = _copy(moves_run, tmp_path)
    doc = yaml.safe_load((folder / "learned.yaml").read_text())
    edit(doc["moves"][0])
    (folder / "learned.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    before = _files(folder)
    for command in (("replay", folder, "--no-video"), ("view", folder)):
        err = _refused(invoke(*command), folder, before)
        assert message in err, (what, err)
    assert not (folder / "replay").exists()


def test_a_result_json_move_of_no_hand_is_refused_by_the_report(invoke, moves_run: Path,
                                                                tmp_path: Path) -> None:
    folder = _copy(moves_run, tmp_path)
    doc = json.loads((folder / "result.json").read_text())
    doc["moves"][0]["free_hand"] = "middle"
    (folder / "result.json").write_text(json.dumps(doc, indent=2))
    err = _refused(invoke("report", folder), folder, _files(folder))
    assert "moves.0.free_hand: must be 'left' or 'right', got 'middle'" in err


MOVE_FIELDS = ["move", "from_bar", "to_bar", "free_hand", "gap", "rise", "success",
               "within_tolerance", "coefficients"]
ODD = st.one_of(st.none(), st.booleans(), st.integers(-3, 40), st.floats(allow_nan=True),
                st.text(max_size=4), st.lists(st.integers(), max_size=2),
                st.dictionaries(st.sampled_from(["r1", "r3", "zz", "t3"]),
                                st.one_of(st.floats(allow_nan=True), st.text(max_size=2)),
                                max_size=3))


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.data())
def test_any_edit_of_a_later_moves_record_is_its_record_or_an_error_at_its_place(
        moves_run: Path, data: st.DataObject) -> None:
    text = (moves_run / "learned.yaml").read_text()
    doc = yaml.safe_load(text)
    move = data.draw(st.integers(0, len(doc["moves"]) - 1))
    field = data.draw(st.sampled_from(MOVE_FIELDS))
    doc["moves"][move][field] = data.draw(ODD)
    with _scratch(moves_run) as folder:
        (folder / "learned.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
        try:
            *_, moves = RunFolder(folder).load()
        except ConfigError as err:
            assert err.problems and all(p.line >= 1 for p in err.problems), str(err)
        else:  # accepted: what is read is what was written, nothing put in its place
            assert moves[move][field] == doc["moves"][move][field]


class _scratch:
    """A copy of a run folder that is removed after the block (hypothesis runs many)."""

    def __init__(self, run: Path) -> None:
        self.run = run

    def __enter__(self) -> Path:
        import tempfile

        self.tmp = Path(tempfile.mkdtemp())
        shutil.copytree(self.run, self.tmp / "run")
        return self.tmp / "run"

    def __exit__(self, *exc: object) -> None:
        shutil.rmtree(self.tmp)


def test_a_ladder_whose_target_comes_before_its_start_is_refused_at_its_place(
        invoke, tmp_path: Path) -> None:
    text = (ROOT / "scenarios" / "overhand.yaml").read_text()
    text = text.replace("  start: 0\n  target: 1", "  start: 1\n  target: 0")
    text = text.replace("../behaviours/", f"{ROOT}/behaviours/")
    path = tmp_path / "back.yaml"
    path.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s.startswith("  target:"))
    result = invoke("check", path)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{path}:{line}:11: ladder.target: bar 0 comes before the "
                                    "start bar 1")


def test_a_secondary_swing_after_the_locomotion_is_refused_by_replay(invoke, moves_run: Path,
                                                                    tmp_path: Path) -> None:
    folder = _copy(moves_run, tmp_path)
    result = invoke("replay", folder, "--set", "continuous.secondary_from=30", "--no-video")
    err = _refused(result, folder, _files(folder))
    assert err.startswith("--set:1:27: continuous.secondary_from: 30 s is after the "
                          "locomotion's start (4.88 s of the tree)")


@pytest.mark.parametrize(("kind", "make", "says"), [
    ("a FIFO", os.mkfifo, "is a FIFO (named pipe), not a file"),
    ("a symbolic link loop", lambda p: (os.symlink(p.with_suffix(".b"), p),
                                        os.symlink(p, p.with_suffix(".b"))),
     "is a symbolic link loop, not a file"),
    ("a folder", os.mkdir, "is a folder, not a file"),
])
def test_a_behaviour_file_that_is_no_file_is_called_what_it_is(invoke, tmp_path: Path,
                                                               kind: str, make, says: str) -> None:
    behaviour = tmp_path / "behaviour.yaml"
    make(behaviour)
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text((ROOT / "scenarios" / "overhand.yaml").read_text().replace(
        "../behaviours/overhand.yaml", str(behaviour)))
    for command in (("check", scenario), ("trial", scenario)):
        result = invoke(*command)
        assert result.exit_code == 2, (kind, result.output)
        assert f"behaviour: '{behaviour}' {says}" in result.stderr, result.stderr
    result = invoke("check", behaviour)  # given itself, it is refused as it is, at once
    assert result.exit_code == 2 and says.replace("is ", "", 1) in result.stderr


@pytest.mark.parametrize(("code", "exit_code", "says"), [
    (errno.EROFS, 2, "the file system is read-only"),
    (errno.ENOSPC, 1, "no space left on the device"),
    (errno.ENOENT, 2, "no such file or folder (it vanished?)"),
])
def test_a_file_system_that_says_no_is_a_line_that_names_the_place(
        invoke, moves_run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        code: int, exit_code: int, says: str) -> None:
    folder = _copy(moves_run, tmp_path)
    (folder / "result.json").unlink()  # a run to resume: it writes resolved_config.json first
    before = _files(folder)
    real = os.replace

    def refuse(src, dst, *args, **kwargs):
        if str(dst).startswith(str(folder)):
            raise OSError(code, os.strerror(code), str(dst))
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr("brachi.runs.atomic.os.replace", refuse)
    result = invoke("learn", "--resume", folder)
    assert result.exit_code == exit_code, result.output
    assert "Traceback" not in result.output
    assert re.search(rf"^{re.escape(str(folder))}/\S+:1:1: cannot write or read there: "
                     rf"{re.escape(says)}$", result.stderr, re.M), result.stderr
    assert _files(folder) == before  # nothing half-written, no temporary file left
    assert not any(p.name.endswith(".tmp") for p in folder.rglob("*"))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"coefficients": {"t3": 0}}, "coefficients: t3: timing coefficient 't3' must be above 0"),
    ({"coefficients": {"zz": 1.0}}, "coefficients: zz: no behaviour names coefficient 'zz'"),
    ({"coefficients": {"r3": "big"}}, "coefficients: r3: must be a finite number, got 'big'"),
    ({"coefficients": {"r3": float("nan")}}, "coefficients: r3: must be a finite number"),
    ({"coefficients": [1.0]}, "coefficients: must be a mapping of coefficient names"),
    ({"overrides": "seed=3"}, "overrides:1:1: give a list of 'KEY=VALUE' texts"),
    ({"overrides": ["seed=1", "ladder.spacing=wide"]},
     "overrides:2:16: ladder.spacing: must be a number, got 'wide'"),
    ({"overrides": ["nothing=1"]}, "overrides:1:1: nothing: no such key 'nothing'"),
])
def test_brachi_load_checks_like_the_command_line(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        brachi.load("overhand", **kwargs)
    assert str(err.value).startswith(message), str(err.value)


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.dictionaries(st.sampled_from(["r3", "r4", "t3", "t4", "zz", "r1", ""]),
                       st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                 st.integers(-5, 5), st.booleans(), st.text(max_size=3),
                                 st.none()), max_size=4),
       st.lists(st.one_of(st.text(max_size=12), st.sampled_from(
           ["seed=2", "ladder.spacing=0.42", "tracker.noise=-1", "robot.mass_scale=x"])),
           max_size=2))
def test_any_python_entry_is_an_environment_or_a_config_error(coefficients: dict,
                                                             overrides: list) -> None:
    try:
        env = brachi.load("overhand", overrides, coefficients=coefficients)
    except ConfigError as err:
        assert err.problems and all(str(p)[:1] not in ("", " ") for p in err.problems)
    else:
        scenario, tree = load_scenario("overhand", overrides)
        env.reset()  # what it accepted runs


def _sweep(tmp_path: Path) -> Path:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(f"name: small\nscenario: {ROOT / 'scenarios' / 'overhand.yaml'}\naxes:\n"
                     "  ladder.spacing: [0.4, 0.42, 0.38]\n")
    return sweep


def _rows(out: Path) -> list[dict]:
    rows = json.loads((out / "sweep.json").read_text())["cells"]
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in rows]


@pytest.mark.slow
def test_a_sweep_stopped_in_a_cell_resumes_to_the_same_rows(tmp_path: Path) -> None:
    env = {**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-m", "brachi", "sweep", str(_sweep(tmp_path)), "--workers", "1"]
    whole = subprocess.run([*command, "--out", str(tmp_path / "whole")], env=env,
                           capture_output=True, text=True, timeout=600)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "cut"
    proc = subprocess.Popen([*command, "--out", str(out)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not (out / "sweep.jsonl").exists() or not (out / "sweep.jsonl").read_text():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "--resume` goes on from there" in err and "Traceback" not in err
    again = subprocess.run([*command, "--out", str(out), "--resume"], env=env,
                           capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert _rows(out) == _rows(tmp_path / "whole")
