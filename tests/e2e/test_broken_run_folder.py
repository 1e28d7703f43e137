"""Every command that reads a run folder, over a broken one: exit 2, one `PATH:LINE:COL:` line
per problem, no traceback, and the folder exactly as it was (no file added, changed or
removed). Resuming a finished run, or a refused resume, changes nothing either."""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brachi.config import ConfigError
from brachi.jobs import JobError

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
PREFIX = re.compile(r"^/\S+:\d+:\d+: ")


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


def _coefficient(folder: Path, value: str) -> None:
    text = (folder / "learned.yaml").read_text()
    (folder / "learned.yaml").write_text(re.sub(r"(\n  t3: )\S+", rf"\g<1>{value}", text))


REPLAY = ("replay", "{run}", "--no-video")
VIEW = ("view", "{run}")
TRIAL = ("trial", str(OVERHAND), "--coefficients", "{run}/learned.yaml")
REPORT = ("report", "{run}")
RESUME = ("learn", "--resume", "{run}")

def _states(npz: bytes | None) -> Callable[[Path], None]:
    """states/ as a report's capture writes it, with arrays files of `npz` bytes (None: none)."""
    def edit(folder: Path) -> None:
        (folder / "states").mkdir()
        trial = {"index": 0, "step": 1, "exact": True, "differences": {}}
        info = {"trials": {label: {**trial, "file": f"states/{label}.npz"}
                           for label in ("first", "final")}, "skipped": {}}
        (folder / "states" / "states.json").write_text(json.dumps(info))
        for label in ("first", "final"):
            if npz is not None:
                (folder / "states" / f"{label}.npz").write_bytes(npz)
    return edit


BROKEN = {  # what is broken -> (how, the commands that read it)
    "learned.yaml: a string": (lambda f: _coefficient(f, "fast"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: timing 0": (lambda f: _coefficient(f, "0"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: unknown name": (_sub("learned.yaml", "coefficients:\n",
                                        "coefficients:\n  zz: 1.0\n"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: a list": (_write("learned.yaml", "- 1\n"), [REPLAY, VIEW, TRIAL]),
    "learned.yaml: bad moves": (_sub("learned.yaml", "coefficients:\n", "moves: [1]\n"
                                     "coefficients:\n"), [REPLAY, VIEW]),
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
    from brachi.jobs import _check_finished, check_report_files
    from brachi.run_folder import RunFolder, resume_run

    files = RunFolder(folder)
    for read in (files.load, lambda: _check_finished(files, resume_run(folder)[3]),
                 lambda: files.read_result(finished=True), files.read_resolved_config):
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


def test_a_report_that_fails_half_way_leaves_the_folder_as_it_was(
        run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from brachi.jobs import make_report
    from brachi.report import page

    folder = tmp_path / "run"
    shutil.copytree(run, folder)
    (folder / "figures").mkdir()
    (folder / "figures" / "old.png").write_bytes(b"old")
    (folder / "report.md").write_text("the last report\n")
    before = _snapshot(folder)
    drawn = []

    def second_fails(figure: object) -> bytes:
        drawn.append(figure)
        if len(drawn) == 2:
            raise RuntimeError("a figure could not be drawn")
        return b"png"

    monkeypatch.setattr(page, "png_bytes", second_fails)
    with pytest.raises(RuntimeError):
        make_report(folder)
    assert len(drawn) == 2 and _snapshot(folder) == before


def test_a_sweep_log_whose_rows_are_not_cells_is_refused(invoke, tmp_path: Path) -> None:
    sweep = tmp_path / "small.yaml"
    sweep.write_text(f"name: small\nscenario: {OVERHAND}\naxes:\n  ladder.spacing: [0.4]\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.jsonl").write_text('{"cell": "a", "success": true, "trials": 3}\n[1, 2]\n'
                                     '{"cell": "b", "succ')  # the last line: cut by a kill
    before = _snapshot(out)
    result = invoke("sweep", sweep, "--out", out, "--resume")
    assert result.exit_code == 2, result.output
    assert (f"{out / 'sweep.jsonl'}:2:1: must be a JSON object (a mapping), got list"
            in result.stderr.splitlines())  # after the progress bar
    assert "Traceback" not in result.output and _snapshot(out) == before
