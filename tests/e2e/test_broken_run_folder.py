"""Every command that reads a run folder, over a broken one: exit 2, one `PATH:LINE:COL:` line
per problem, no traceback, and the folder exactly as it was (no file added, changed or
removed). Resuming a finished run, or a refused resume, changes nothing either."""

from __future__ import annotations

import io
import json
import re
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brachi.config import ConfigError
from brachi.jobs import JobError

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
PREFIX = re.compile(r"^/\S+(:\d+:\d+|\.npz): ")  # an npz file's problem has no line


def placed(problem) -> bool:
    """A problem printed as PATH:LINE:COL: (a path an edit made odd, with a space or a form
    feed in it, too)."""
    return bool(problem.file) and problem.line >= 1 and problem.col >= 1 and \
        str(problem).startswith(f"{problem.file}:{problem.line}:{problem.col}: ")


@pytest.fixture(scope="module")
def run(invoke, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished run of two trials."""
    out = tmp_path_factory.mktemp("broken") / "run"
    result = invoke("learn", OVERHAND, "--out", out, "--max-trials", "2", "--no-report",
                    "--workers", "1")
    assert result.exit_code == 1, result.output
    return out


def _sub(name: str, old: str, new: str) -> Callable[[Path], None]:
    def edit(folder: Path) -> None:
        text = (folder / name).read_text()
        assert old in text
        (folder / name).write_text(text.replace(old, new, 1))
    return edit


def _write(name: str, text: str) -> Callable[[Path], None]:
    return lambda folder: (folder / name).write_text(text)


def _cut(name: str) -> Callable[[Path], None]:
    def edit(folder: Path) -> None:
        text = (folder / name).read_text()
        (folder / name).write_text(text[: len(text) // 2])
    return edit


def _drop(name: str, key: str) -> Callable[[Path], None]:
    def edit(folder: Path) -> None:
        doc = json.loads((folder / name).read_text())
        del doc[key]
        (folder / name).write_text(json.dumps(doc))
    return edit


def _drop_trial_index(folder: Path, name: str) -> None:
    doc = json.loads((folder / "result.json").read_text())
    del doc["trials"][-1]["error"][name]
    (folder / "result.json").write_text(json.dumps(doc, indent=2))


def _coefficient(folder: Path, value: str) -> None:
    text = (folder / "learned.yaml").read_text()
    (folder / "learned.yaml").write_text(re.sub(r"(\n  t3: )\S+", rf"\g<1>{value}", text))


REPLAY = ("replay", "{run}", "--no-video")
VIEW = ("view", "{run}")
TRIAL = ("trial", str(OVERHAND), "--coefficients", "{run}/learned.yaml")
REPORT = ("report", "{run}")
RESUME = ("learn", "--resume", "{run}")

def trial_arrays(**changes: object) -> dict[str, np.ndarray]:
    """A trial's arrays as a report's capture saves them (4 samples, 2 joints, a track of 3
    samples of the free hand, cog and com), with ``changes`` (None: that array left out)."""
    arrays = {"time": np.arange(4) * 0.002, "set_point": np.zeros((4, 2)),
              "planned": np.zeros((4, 2)), "actual": np.zeros((4, 2)),
              "torque": np.zeros((4, 2)), "torque_limit": np.ones((2, 2)) * [-1, 1],
              "joints": np.array(["elbow_l", "elbow_r"]), "track_time": np.arange(3) / 60,
              "track_names": np.array(["hand_l", "cog", "com"]),
              "track_points": np.zeros((3, 3, 3)), "qpos_time": np.arange(3) / 60,
              "qpos": np.zeros((3, 5)), "catch_time": np.array(np.nan),
              "release_time": np.array(0.5), "index": np.array(0), "seed": np.array(7)}
    arrays.update(changes)
    return {k: v for k, v in arrays.items() if v is not None}


def npz(arrays: dict[str, np.ndarray]) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def _states(first: bytes | None, final: bytes | None = None,
            strobe: bytes | None = None) -> Callable[[Path], None]:
    """states/ as a report's capture writes it, with arrays files of these bytes (`final`:
    the first's by default; None: no such file)."""
    def edit(folder: Path) -> None:
        (folder / "states").mkdir()
        trial = {"index": 0, "step": 1, "exact": True, "differences": {}}
        info = {"trials": {label: {**trial, "file": f"states/{label}.npz"}
                           for label in ("first", "final")}, "skipped": {},
                "free_hand": "hand_l", "learned_joints": {"elbow_l": ["locomotion/reach"]}}
        if strobe is not None:
            info["strobe"] = {"file": "states/strobe.npz", "frames": 2}
            (folder / "states" / "strobe.npz").write_bytes(strobe)
        (folder / "states" / "states.json").write_text(json.dumps(info))
        for label, data in (("first", first), ("final", first if final is None else final)):
            if data is not None:
                (folder / "states" / f"{label}.npz").write_bytes(data)
    return edit


GOOD_NPZ = npz(trial_arrays())
STROBE = {"frames": np.zeros((2, 4, 6, 3), np.uint8), "background": np.zeros((4, 6, 3),
                                                                            np.uint8),
          "times": np.array([0.5, 0.9])}


BROKEN = {  # what is broken -> (how, the commands that read it)
    "learned.yaml: a string": (lambda f: _coefficient(f, "fast"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: timing 0": (lambda f: _coefficient(f, "0"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: unknown name": (_sub("learned.yaml", "coefficients:\n",
                                        "coefficients:\n  zz: 1.0\n"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: a list": (_write("learned.yaml", "- 1\n"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: bad moves": (_sub("learned.yaml", "coefficients:\n", "moves: [1]\n"
                                     "coefficients:\n"), [REPLAY, VIEW]),
    "learned.yaml: a move of no hand": (_sub("learned.yaml", "coefficients:\n", (
        "moves:\n- {move: 1, from_bar: 1, to_bar: 2, free_hand: up, gap: 0.4, rise: 0.0,\n"
        "   success: true, coefficients: {r3: 1.0}}\ncoefficients:\n")), [REPLAY, VIEW]),
    "learned.yaml: a move without its number": (_sub("learned.yaml", "coefficients:\n", (
        "moves:\n- {from_bar: 1, to_bar: 2, free_hand: left, gap: 0.4, rise: 0.0,\n"
        "   success: true, coefficients: {r3: 1.0}}\ncoefficients:\n")), [REPLAY, VIEW]),
    "config.json: scenario gone": (_sub("config.json", '"scenario_file": "',
                                        '"scenario_file": "/gone'), [REPLAY, VIEW, RESUME]),
    "config.json: truncated": (_cut("config.json"), [REPLAY, VIEW, RESUME]),
    "config.json: a list": (_write("config.json", "[1, 2]\n"), [REPLAY, VIEW, RESUME]),
    "config.json: no overrides": (_drop("config.json", "overrides"), [REPLAY, VIEW, RESUME]),
    "config.json: bad override": (_sub("config.json", '"overrides": []',
                                       '"overrides": ["ladder.spacing=wide"]'),
                                  [REPLAY, VIEW, RESUME]),
    "resolved_config.json: truncated": (_cut("resolved_config.json"), [REPORT, RESUME]),
    "resolved_config.json: no scenario": (_drop("resolved_config.json", "scenario"),
                                          [REPORT, RESUME]),
    "resolved_config.json: bad ladder": (_sub("resolved_config.json", '"spacing": 0.4',
                                              '"spacing": "wide"'), [REPORT]),
    "result.json: truncated": (_cut("result.json"), [REPORT, RESUME]),
    "result.json: a number": (_write("result.json", "3\n"), [REPORT, RESUME]),
    "result.json: no trials": (_drop("result.json", "trials"), [REPORT, RESUME]),
    "states.json: a list": (lambda f: (_states(b"")(f), _write("states/states.json", "[]")(f)),
                            [REPORT]),
    "states.json: no arrays": (_states(None), [REPORT]),
    "states: not npz": (_states(b"PK\x03\x04 cut short"), [REPORT]),
    "states: an array missing": (_states(npz(trial_arrays(track_time=None))), [REPORT]),
    "states: lengths disagree": (_states(GOOD_NPZ, npz(trial_arrays(
        torque=np.zeros((3, 2))))), [REPORT]),
    "states: text for numbers": (_states(npz(trial_arrays(catch_time=np.array("x")))),
                                 [REPORT]),
    "states: the hand not tracked": (_states(npz(trial_arrays(
        track_names=np.array(["neck", "cog", "com"])))), [REPORT]),
    "states: strobe not RGB": (_states(GOOD_NPZ, strobe=npz({**STROBE, "frames": np.zeros(
        (2, 4, 6), np.uint8)})), [REPORT]),
    "states: strobe of no frames": (_states(GOOD_NPZ, strobe=npz({**STROBE, "frames": np.zeros(
        (0, 4, 6, 3), np.uint8), "times": np.zeros(0)})), [REPORT]),
    "states.json: learned_joints not lists": (lambda f: (_states(GOOD_NPZ)(f), _sub(
        "states/states.json", '["locomotion/reach"]', "true")(f)), [REPORT]),
    "result.json: a trial without an index": (lambda f: _drop_trial_index(f, "x_neck"),
                                              [REPORT]),
    "result.json: a bad move record": (_sub("result.json", '"success":',
                                            '"moves": [{"move": 1}], "success":'), [REPORT]),
    "trials.jsonl: a bad line": (_sub("trials.jsonl", '"index": 1', '"index": "1"'), [RESUME]),
    "trials.jsonl: nested deep": (_write("trials.jsonl", "[" * 100_000 + "\n"), [RESUME]),
}


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b"<dir>"
            for p in sorted(folder.rglob("*"))}


CASES = [(what, command) for what, (_, commands) in BROKEN.items() for command in commands]


@pytest.mark.parametrize(("what", "command"), CASES,
                         ids=[f"{w} / {c[0]}" for w, c in CASES])
def test_a_broken_run_folder_is_refused_and_left_as_it_was(invoke, run: Path, tmp_path: Path,
                                                          what: str, command: tuple) -> None:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    BROKEN[what][0](folder)
    before = _snapshot(folder)
    result = invoke(*[a.format(run=folder) for a in command])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = result.stderr.splitlines()
    assert lines and all(PREFIX.match(line) for line in lines), result.stderr
    assert str(folder) in lines[0]
    assert _snapshot(folder) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # nothing beside it either


def test_resuming_a_finished_run_says_so_and_changes_nothing(invoke, run: Path,
                                                             tmp_path: Path) -> None:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    before = _snapshot(folder)
    result = invoke("learn", "--resume", folder)
    assert result.exit_code == 2
    assert result.stderr == (f"{folder / 'result.json'}:1:1: the run finished (2 trials, "
                             "success: no): nothing to resume; start a new run with "
                             "`brachi learn`\n")
    assert _snapshot(folder) == before


def test_a_refused_resume_changes_nothing(invoke, run: Path, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    (folder / "result.json").unlink()  # killed before the end
    lines = (folder / "trials.jsonl").read_text().splitlines()
    record = json.loads(lines[1])
    record["coefficients"]["r3"] += 1e-9  # not the trial the learner asks for
    (folder / "trials.jsonl").write_text(f"{lines[0]}\n{json.dumps(record)}\n{lines[1][:20]}")
    before = _snapshot(folder)
    result = invoke("learn", "--resume", folder)
    assert result.exit_code == 2, result.output
    assert f"\n{folder / 'trials.jsonl'}:2:1: coefficients: trial 1 was recorded with" in \
        result.stderr  # after the progress lines
    assert _snapshot(folder) == before


def test_replay_of_a_bad_ladder_leaves_no_replay_folder(invoke, run: Path,
                                                        tmp_path: Path) -> None:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    ladder = tmp_path / "ladder.yaml"
    ladder.write_text("ladder: {spacing: 9}\n")
    before = _snapshot(folder)
    result = invoke("replay", folder, "--ladder", ladder, "--no-video")
    assert result.exit_code == 2 and PREFIX.match(result.stderr), result.output
    assert _snapshot(folder) == before
    result = invoke("replay", folder, "--bars", "1", "--no-video")  # refused by its option
    assert result.exit_code == 2
    assert _snapshot(folder) == before


# --------------------------------------------------------------------------- fuzzing

FILES = ["learned.yaml", "config.json", "resolved_config.json", "result.json", "trials.jsonl"]
VALUES = [None, "x", "", -1, 0, 1e308, 10**30, True, [], {}, [1], {"a": 1}, "ladder.x=1"]


def _paths(data: object, prefix: tuple = ()) -> list[tuple]:
    """Every place in nested JSON data (a path of keys and indices)."""
    out = [prefix]
    if isinstance(data, dict):
        for key, value in list(data.items())[:30]:
            out += _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data[:5]):
            out += _paths(value, (*prefix, i))
    return out


@st.composite
def broken_file(draw: st.DrawFn, run: Path) -> tuple[str, bytes]:
    """One run-folder file after a random structural or textual edit."""
    name = draw(st.sampled_from(FILES))
    text = (run / name).read_text()
    kind = draw(st.sampled_from(["truncate", "junk", "value", "delete"]))
    if kind == "truncate":
        return name, text[: draw(st.integers(0, len(text)))].encode()
    if kind == "junk":
        at = draw(st.integers(0, len(text)))
        junk = draw(st.sampled_from(list('{}[]":,\n\\') + ["\x00", "\xff", "NaN", "1e999"]))
        return name, (text[:at] + junk + text[at + draw(st.integers(0, 2)):]).encode("utf-8",
                                                                                    "replace")
    lines = text.splitlines()
    i = draw(st.integers(0, len(lines) - 1)) if name == "trials.jsonl" else None
    data = yaml.safe_load(text) if name.endswith(".yaml") else json.loads(
        lines[i] if i is not None else text)
    path = draw(st.sampled_from(_paths(data)))
    value = draw(st.sampled_from(VALUES))
    if not path:
        data = value
    else:
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        if kind == "delete" and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = value
    if name.endswith(".yaml"):
        out = yaml.safe_dump(data)
    elif i is not None:
        lines[i] = json.dumps(data)
        out = "\n".join(lines) + "\n"
    else:
        out = json.dumps(data)
    return name, out.encode()


def _every_reader(folder: Path) -> None:
    from brachi.jobs import check_finished, check_report_files
    from brachi.runs import RunFolder, resume_run

    files = RunFolder(folder)
    for read in (files.load, lambda: check_finished(files, resume_run(folder).trials,
                                                     *files.read_resolved_config()[:1], True),
                 lambda: files.read_result(), files.read_resolved_config):
        try:
            read()
        except ConfigError as err:
            assert err.problems and all(placed(p) or str(p).startswith("--set:")
                                        for p in err.problems), str(err)
        except JobError:
            pass
    try:
        check_report_files(folder)  # what make_report checks before it draws anything
    except ConfigError as err:
        assert all(placed(p) for p in err.problems), str(err)


@pytest.mark.slow
def test_random_edits_of_run_folder_files_end_in_config_errors(run: Path) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"

        @settings(max_examples=100, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow])
        @given(broken_file(run))
        def check(edit: tuple[str, bytes]) -> None:
            shutil.rmtree(folder, ignore_errors=True)
            shutil.copytree(run, folder)
            (folder / edit[0]).write_bytes(edit[1])
            _every_reader(folder)

        check()


@pytest.mark.parametrize("workers", [1, 2])
def test_a_report_that_fails_half_way_leaves_the_folder_as_it_was(
        run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, workers: int) -> None:
    from brachi.jobs import make_report
    from brachi.report import drawing

    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    (folder / "figures").mkdir()
    (folder / "figures" / "old.png").write_bytes(b"old")
    (folder / "report.md").write_text("the last report\n")
    before = _snapshot(folder)
    drawn = []

    def second_fails(figure) -> bytes:  # the run's figures: errors, then coefficients
        drawn.append(figure)
        if figure.axes[0].get_title().startswith("activation coefficients"):
            raise RuntimeError("a figure could not be drawn")
        return b"png"

    monkeypatch.setattr(drawing, "png_bytes", second_fails)
    with pytest.raises(RuntimeError, match="could not be drawn"):
        make_report(folder, workers)  # 2: in a worker process, raised here
    assert _snapshot(folder) == before
    assert len(drawn) == (2 if workers == 1 else 0)  # a worker's list is its own


def test_a_sweep_log_whose_rows_are_not_cells_is_refused(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(f"name: small\nscenario: {OVERHAND}\naxes:\n  ladder.spacing: [0.4]\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.jsonl").write_text('{"cell": "ladder.spacing=0.4;learner=newton;repeat=0", '
                                     '"success": true, "trials": 3}\n[1, 2]\n'
                                     '{"cell": "b", "succ')  # the last line: cut by a kill
    before = _snapshot(out)
    result = invoke("sweep", sweep, "--out", out, "--resume")
    assert result.exit_code == 2, result.output
    assert (f"{out / 'sweep.jsonl'}:2:1: must be a JSON object (a mapping), got list"
            in result.stderr.splitlines())  # after the progress bar
    assert "Traceback" not in result.output and _snapshot(out) == before


@pytest.mark.parametrize(("what", "expected"), [
    ("states: an array missing", "{run}/states/first.npz: track_time: missing: a report's "
     "capture writes it"),
    ("states: lengths disagree", "{run}/states/final.npz: torque: must have shape (T, nu) with "
     "T = 4 (from time), got (3, 2)"),
    ("states: text for numbers", "{run}/states/first.npz: catch_time: must hold numbers, got "
     "dtype <U1"),
    ("states: the hand not tracked", "{run}/states/first.npz: track_names: has no point "
     "'hand_l' (the report draws it)"),
    ("states: strobe of no frames", "{run}/states/strobe.npz: frames: must have shape "
     "(F, H, W, 3) with F >= 1, got (0, 4, 6, 3)"),
    ("result.json: a trial without an index", "{run}/result.json:{line}:16: trials.1.error: "
     "no value of the index 'x_neck'"),
])
def test_a_bad_arrays_file_or_record_names_what_is_wrong(invoke, run: Path, tmp_path: Path,
                                                        what: str, expected: str) -> None:
    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    BROKEN[what][0](folder)
    result = invoke("report", folder)
    assert result.exit_code == 2, result.output
    text = (folder / "result.json").read_text().splitlines()
    line = 1 + max(i for i, t in enumerate(text) if t.strip() == '"error": {')
    assert result.stderr.splitlines()[0] == expected.format(run=folder, line=line)


def _small_sweep(tmp_path: Path) -> Path:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(f"name: small\nscenario: {OVERHAND}\naxes:\n  ladder.spacing: [0.4, 0.42]\n")
    return sweep


@pytest.mark.parametrize(("log", "expected"), [
    ('{"cell": "ladder.spacing=0.4;learner=newton;repeat=0", "success": true, "trials": 3}\n'
     '{"cell": "ladder.spacing=0.5;learner=newton;repeat=0", "success": true, "trials": 3}\n',
     "2:1: cell: 'ladder.spacing=0.5;learner=newton;repeat=0' is no cell of the sweep (was the "
     "sweep file changed since?): resuming would mix two sweeps"),
    ('{"cell": "ladder.spacing=0.4;le\n'
     '{"cell": "ladder.spacing=0.42;learner=newton;repeat=0", "success": true, "trials": 3}\n',
     "1:10: not JSON: Unterminated string starting at"),
])
def test_a_sweep_log_with_a_bad_line_before_the_last_is_refused(invoke, tmp_path: Path,
                                                                 log: str, expected: str) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.jsonl").write_text(log)
    before = _snapshot(out)
    result = invoke("sweep", _small_sweep(tmp_path), "--out", out, "--resume")
    assert result.exit_code == 2, result.output
    assert [line for line in result.stderr.splitlines() if line.startswith(str(out))] == [
        f"{out / 'sweep.jsonl'}:{expected}"]
    assert _snapshot(out) == before


def test_resuming_a_sweep_drops_the_line_a_kill_cut_before_appending(
        invoke, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from brachi.studies import sweep as sweeps

    def fake_cell(base: str, cell) -> dict:  # no learn run: the log is what is tested
        return {"cell": cell.id, "overrides": dict(cell.overrides), "learner": cell.learner,
                "seed": cell.seed, "success": False, "steps": 1, "trials": 2,
                "bar_to_bar": None, "message": "fake", "wall_s": 0.0}

    monkeypatch.setattr(sweeps, "run_cell", fake_cell)
    out = tmp_path / "out"
    out.mkdir()
    first = '{"cell": "ladder.spacing=0.4;learner=newton;repeat=0", "success": true, "trials": 3}\n'
    (out / "sweep.jsonl").write_text(first + '{"cell": "ladder.spacing=0.42;lea')
    result = invoke("sweep", _small_sweep(tmp_path), "--out", out, "--resume", "--workers", "1")
    assert result.exit_code in (0, 1), (result.output, result.exception)
    lines = (out / "sweep.jsonl").read_text().splitlines(keepends=True)
    assert lines[0] == first and len(lines) == 2
    assert json.loads(lines[1])["cell"] == "ladder.spacing=0.42;learner=newton;repeat=0"
