"""The command line over randomly broken files of every kind brachi reads: the shipped YAML
(scenario, behaviour, sweep, ladder) and each file of a run folder (learned.yaml, config.json,
resolved_config.json, result.json, trials.jsonl, states/states.json and its npz files,
replay/replay.json). Each command that reads the file runs as a user would run it, and the
only things asserted are: exit 0 (or the command's documented 1), or exit 2 with every line
`PATH:LINE:COL: ...` (`PATH: ...` for an npz file, `--OPTION:LINE:COL: ...`); never a
traceback; and on exit 2 the run folder exactly as it was.

Derandomized (the same edits on every machine); about 40 s on 2 cores.
"""

from __future__ import annotations

import io
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
LINE = re.compile(r"^(/\S+:\d+:\d+|/\S+\.npz|--[a-z-]+:\d+:\d+): ")

RUN_FILES = ["learned.yaml", "config.json", "resolved_config.json", "result.json",
             "trials.jsonl", "states/states.json", "states/first.npz", "states/final.npz",
             "states/strobe.npz", "replay/replay.json"]
SHIPPED = {"scenario": "scenarios/overhand.yaml", "behaviour": "behaviours/overhand.yaml",
           "sweep": "scenarios/sweeps/overhand-robustness.yaml",
           "ladder": "scenarios/ladders/irregular-b.yaml"}
# file -> the commands that read it ({run}: the run folder, {file}: the edited file), with the
# exit codes besides 0 and 2 each may give: learn and replay exit 1 when they did not succeed
READERS: dict[str, list[tuple[tuple[str, ...], tuple[int, ...]]]] = {
    "learned.yaml": [(("replay", "{run}", "--no-video", "--bars", "2"), (1,)),
                     (("trial", str(OVERHAND), "--coefficients", "{file}"), ())],
    "config.json": [(("replay", "{run}", "--no-video", "--bars", "2"), (1,)),
                    (("learn", "--resume", "{run}"), (1,))],
    "resolved_config.json": [(("report", "{run}"), ()), (("learn", "--resume", "{run}"), (1,))],
    "result.json": [(("report", "{run}"), ()), (("learn", "--resume", "{run}"), (1,))],
    "trials.jsonl": [(("learn", "--resume", "{run}"), (1,))],
    "states/states.json": [(("report", "{run}"), ())],
    "states/first.npz": [(("report", "{run}"), ())],
    "states/final.npz": [(("report", "{run}"), ())],
    "states/strobe.npz": [(("report", "{run}"), ())],
    "replay/replay.json": [(("report", "{run}"), ()),
                           (("replay", "{run}", "--no-video", "--bars", "2"), (1,))],
    "scenario": [(("check", "{file}"), ())],
    "behaviour": [(("check", "{file}"), ()), (("tree", "{file}"), ()),
                  (("diff", "{file}", str(ROOT / "behaviours" / "overhand.yaml")), (1,))],
    "sweep": [(("check", "{file}"), ())],
    "ladder": [(("check", "{file}"), ())],
}
VALUES = [None, "x", "", -1, 0, 0.5, 1e308, 10**30, True, [], {}, [1], {"a": 1}, "ladder.x=1"]


@pytest.fixture(scope="module")
def run(invoke, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished run of two trials with its report (states/) and a replay (replay/)."""
    out = tmp_path_factory.mktemp("fuzz") / "run"
    result = invoke("learn", OVERHAND, "--out", out, "--max-trials", "2", "--workers", "1")
    assert result.exit_code == 1, result.output
    result = invoke("replay", out, "--no-video", "--bars", "2")
    assert result.exit_code in (0, 1), result.output
    if not (out / "states" / "strobe.npz").exists():  # no GL here: a strobe of the same form
        _put_strobe(out)
    shutil.rmtree(out / "figures")  # a report writes them again: keep the snapshots small
    for page in ("report.html", "report.md"):
        (out / page).unlink()
    return out


def _put_strobe(out: Path) -> None:
    buffer = io.BytesIO()
    np.savez(buffer, frames=np.zeros((2, 8, 8, 3), np.uint8),
             background=np.zeros((8, 8, 3), np.uint8), times=np.array([5.0, 5.5]))
    (out / "states" / "strobe.npz").write_bytes(buffer.getvalue())
    info = json.loads((out / "states" / "states.json").read_text())
    info["strobe"] = {"file": "states/strobe.npz", "frames": 2}
    info["skipped"].pop("strobe", None)
    (out / "states" / "states.json").write_text(json.dumps(info, indent=2))


def _places(data: object, prefix: tuple = ()) -> list[tuple]:
    """Every place in nested data (a path of keys and indices), a few of each list."""
    out = [prefix]
    if isinstance(data, dict):
        for key, value in list(data.items())[:40]:
            out += _places(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data[:3]):
            out += _places(value, (*prefix, i))
    return out


def _edit_data(draw: st.DrawFn, data: object) -> object:
    """``data`` with one value replaced, or one key deleted."""
    path = draw(st.sampled_from(_places(data)))
    value = draw(st.sampled_from(VALUES))
    if not path:
        return value
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if draw(st.booleans()) and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return data


def _edit_text(draw: st.DrawFn, name: str, text: str) -> bytes:
    kind = draw(st.sampled_from(["truncate", "junk", "structure", "structure"]))
    if kind == "truncate":
        return text[: draw(st.integers(0, len(text)))].encode()
    if kind == "junk":
        at = draw(st.integers(0, len(text)))
        junk = draw(st.sampled_from(list('{}[]":,\n\\&*!|>-') + ["\x00", "\xff", "NaN",
                                                                    "1e999", "\t"]))
        cut = draw(st.integers(0, 2))
        return (text[:at] + junk + text[at + cut:]).encode("utf-8", "replace")
    if name.endswith(".jsonl"):
        lines = text.splitlines()
        i = draw(st.integers(0, len(lines) - 1))
        lines[i] = json.dumps(_edit_data(draw, json.loads(lines[i])))
        return ("\n".join(lines) + "\n").encode()
    if name.endswith(".json"):
        return json.dumps(_edit_data(draw, json.loads(text)), indent=2).encode()
    return yaml.safe_dump(_edit_data(draw, yaml.safe_load(text)), sort_keys=False).encode()


def _edit_npz(draw: st.DrawFn, raw: bytes) -> bytes:
    kind = draw(st.sampled_from(["truncate", "drop", "shape", "dtype", "scalar", "empty"]))
    if kind == "truncate":
        return raw[: draw(st.integers(0, len(raw) - 1))]
    with np.load(io.BytesIO(raw)) as data:
        arrays = {k: data[k] for k in data.files}
    name = draw(st.sampled_from(sorted(arrays)))
    array = arrays[name]
    if kind == "drop":
        del arrays[name]
    elif kind == "shape":
        arrays[name] = array.reshape(-1)[: max(1, array.size // 2)] if array.ndim else \
            np.zeros(3)
    elif kind == "dtype":
        arrays[name] = array.astype(str) if array.dtype.kind != "U" else np.arange(array.size)
    elif kind == "scalar":
        arrays[name] = np.array(1.5)
    else:
        arrays[name] = np.zeros((0, *array.shape[1:]), array.dtype) if array.ndim else \
            np.zeros(0)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


@st.composite
def broken(draw: st.DrawFn, run: Path) -> tuple[str, bytes]:
    """(which file, its broken bytes): a run-folder file or a shipped YAML file."""
    which = draw(st.sampled_from([*RUN_FILES, *SHIPPED]))
    if which.endswith(".npz"):
        return which, _edit_npz(draw, (run / which).read_bytes())
    source = run / which if which in RUN_FILES else ROOT / SHIPPED[which]
    return which, _edit_text(draw, which, source.read_text(encoding="utf-8"))


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b"<dir>"
            for p in sorted(folder.rglob("*"))}


def _check(invoke, args: list[str], codes: tuple[int, ...], folder: Path) -> None:
    before = _snapshot(folder)
    result = invoke(*args)
    shown = f"{' '.join(args)}\n{result.output}"
    assert "Traceback" not in result.output, shown
    assert result.exit_code in (0, 2, *codes), (shown, result.exception)
    if result.exit_code == 2:
        lines = [line for line in result.stderr.splitlines() if LINE.match(line)]
        assert lines, shown
        assert _snapshot(folder) == before, shown


@pytest.mark.slow
def test_the_command_line_over_broken_files_of_every_kind(invoke, run: Path,
                                                          tmp_path: Path) -> None:
    folder, shipped = tmp_path / "run", tmp_path / "shipped"
    for part in ("scenarios", "behaviours"):  # relative references kept
        shutil.copytree(ROOT / part, shipped / part)
    seen: set[str] = set()

    @settings(max_examples=45, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(broken(run))
    def check(edit: tuple[str, bytes]) -> None:
        which, data = edit
        seen.add(which)
        shutil.rmtree(folder, ignore_errors=True)
        shutil.copytree(run, folder)
        target = folder / which if which in RUN_FILES else shipped / SHIPPED[which]
        original = target.read_bytes()
        target.write_bytes(data)
        try:
            for command, codes in READERS[which]:
                args = [a.format(run=folder, file=target) for a in command]
                _check(invoke, args, codes, folder)
        finally:
            target.write_bytes(original)

    check()
    assert len(seen) >= 10, seen  # most kinds of file were broken at least once
