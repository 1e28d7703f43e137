"""`brachi.runs.records`: one loader per run-folder file, each bad content a ConfigError at
`PATH:LINE:COL: field: message`; `ReplayFolder.staged` leaves nothing behind on an error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from brachi.config import ConfigError, load_behaviour, load_scenario
from brachi.runs.checks import load_learned, resolved_models
from brachi.runs.folder import RunFolder, config_doc
from brachi.runs.jsonfile import read_json

ROOT = Path(__file__).resolve().parents[2]
TREE = load_behaviour(ROOT / "behaviours" / "overhand.yaml")


def problems(call, *args) -> list[str]:
    with pytest.raises(ConfigError) as info:
        call(*args)
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize(("text", "expect"), [
    ('{"a": 1,\n  "b": }', "2:8: not JSON: Expecting value"),
    ("", "1:1: not JSON: Expecting value"),
    ("[" * 100_000, "1:1: not JSON brachi reads: nested too deep"),
    ('{"a": ' + "9" * 5000 + "}", "1:1: not JSON brachi reads: Exceeds the limit"),
])
def test_json_errors_at_their_line_and_column(tmp_path: Path, text: str, expect: str) -> None:
    path = tmp_path / "result.json"
    path.write_text(text)
    [line] = problems(read_json, path)
    assert line.startswith(f"{path}:{expect}")


def test_a_missing_or_undecodable_json_file(tmp_path: Path) -> None:
    assert problems(read_json, tmp_path / "x.json") == [
        f"{tmp_path / 'x.json'}:1:1: not found: give a run folder written by `brachi learn`"]
    (tmp_path / "y.json").write_bytes(b'{\n"a": "\xff"}')
    assert problems(read_json, tmp_path / "y.json") == [
        f"{tmp_path / 'y.json'}:2:1: file is not UTF-8 text"]


def test_config_json_names_each_bad_field(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    (tmp_path / "config.json").write_text('{"scenario_file": 3, "max_trials": 0, "x": 1}')
    path = tmp_path / "config.json"
    assert problems(folder.read_settings) == [
        f"{path}:1:19: scenario_file: must be text, got 3",  # each at its value
        f"{path}:1:1: overrides: field required",
        f"{path}:1:36: max_trials: must be greater than or equal to 1, got 0",
        f"{path}:1:39: x: unknown key 'x'"]  # at its key


def test_resolved_config_without_scenario_is_a_config_error(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    (tmp_path / "resolved_config.json").write_text('{"behaviour": {}}')
    assert problems(folder.read_resolved_config) == [
        f"{tmp_path / 'resolved_config.json'}:1:1: scenario: field required"]


def test_resolved_config_is_checked_as_a_scenario_file_is(tmp_path: Path) -> None:
    doc = json.loads(json.dumps(config_doc(*load_scenario(ROOT / "scenarios" / "overhand.yaml"))))
    doc["scenario"]["tracker"]["markers"] = ["hand_r"]  # the indices read hand_l
    doc["behaviour"]["posture"] = {"elbow_z": 0.0}
    path = tmp_path / "resolved_config.json"
    assert problems(resolved_models, path, doc) == [
        f"{path}:1:1: behaviour.posture.elbow_z: unknown joint 'elbow_z' (did you mean "
        "'elbow_r'?)"]
    del doc["behaviour"]["posture"]
    assert problems(resolved_models, path, doc)[0].startswith(
        f"{path}:1:1: scenario.indices.d_hand.of: marker 'hand_l' is not followed")
    doc["scenario"]["tracker"]["markers"] = ["hand_l", "hand_r", "neck", "cog", "com"][:1]
    assert problems(resolved_models, path, doc, ["ladder.spacing=wide"]) == [
        "--set:1:16: ladder.spacing: must be a number, got 'wide'"]


def test_result_json_needs_every_field_of_its_record(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path)
    (tmp_path / "result.json").write_text('{"success": false}')
    found = problems(folder.read_result)
    assert f"{tmp_path / 'result.json'}:1:1: trials: field required" in found
    assert f"{tmp_path / 'result.json'}:1:1: scenario: field required" in found
    (tmp_path / "result.json").write_text('{"success": "no", "trials": [{"index": 0}]}')
    found = problems(folder.read_result)
    assert f"{tmp_path / 'result.json'}:1:13: success: must be true or false, got 'no'" in found
    assert f"{tmp_path / 'result.json'}:1:30: trials.0.step: field required" in found


@pytest.mark.parametrize(("text", "expect"), [
    ("coefficients: {r3: fast}\n", "1:20: coefficients.r3: must be a number, got 'fast'"),
    ("coefficients: {r3: true}\n", "1:20: coefficients.r3: must be a number, got true"),
    ("coefficients:\n  zz: 1.0\n", "2:3: coefficients.zz: no behaviour names coefficient 'zz'"),
    ("coefficients: {t3: 0}\n",
     "1:20: coefficients.t3: timing coefficient 't3' must be above 0 (Eq. 2), got 0"),
    ("coefficients: {t3: 1}\nmoves:\n  - {free_hand: right, gap: 0.4, rise: 0, success: true,"
     " within_tolerance: true, coefficients: {t4: -1}, move: 1, from_bar: 1, to_bar: 2}\n",
     "3:101: moves.0.coefficients.t4: timing coefficient 't4' must be above 0 (Eq. 2), got -1"),
    ("coefficients: {t3: 2.3}\n",
     "1:20: coefficients.t3: timing coefficient 't3' 2.3 would move its onset past its "
     "window's margin, where Eq. 2 holds it (acting as 2): give a value in [0.04082, 2]"),
    ("- 1\n", "1:1: the file must be a mapping of keys such as 'name: ...', got a list"),
    ("scenario: x\n", "1:1: coefficients: field required"),
])
def test_learned_yaml_is_checked_against_the_tree(tmp_path: Path, text: str,
                                                  expect: str) -> None:
    path = tmp_path / "learned.yaml"
    path.write_text(text)
    assert problems(load_learned, path, TREE)[0] == f"{path}:{expect}"


def test_a_good_learned_yaml(tmp_path: Path) -> None:
    path = tmp_path / "learned.yaml"
    path.write_text("scenario: overhand\nsuccess: true\ncoefficients: {r3: 1, t3: 0.9}\n")
    learned = load_learned(path, TREE)
    assert learned.coefficients == {"r3": 1.0, "t3": 0.9} and learned.moves == []


def test_a_replay_that_fails_leaves_no_folder(tmp_path: Path) -> None:
    replay = RunFolder(tmp_path / "run").replay()
    with pytest.raises(RuntimeError), replay.staged() as staging:
        staging.write_doc({"moves": []})
        raise RuntimeError("the video encoder broke")
    assert list(tmp_path.iterdir()) == []
    with replay.staged() as staging:
        staging.write_doc({"moves": []})
    assert [p.name for p in replay.path.iterdir()] == ["replay.json"]
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["replay"]


def test_an_arrays_file_is_checked_array_by_array() -> None:
    import numpy as np

    from brachi.runs.arrays import check_arrays

    spec = {"time": ("fiu", ("T",)), "values": ("fiu", ("T", "n", 3)), "names": ("U", ("n",)),
            "count": ("iu", ())}
    good = {"time": np.zeros(5), "values": np.zeros((5, 2, 3)), "names": np.array(["a", "b"]),
            "count": np.array(4)}
    assert check_arrays("a.npz", good, spec) == []
    bad = {"time": np.zeros(5), "values": np.zeros((4, 2, 3)), "names": np.arange(2)}
    assert [str(p) for p in check_arrays("a.npz", bad, spec)] == [
        "a.npz: values: must have shape (T, n, 3) with T = 5 (from time), got (4, 2, 3)",
        "a.npz: names: must hold text, got dtype int64",
        "a.npz: count: missing: a report's capture writes it"]
    assert [str(p) for p in check_arrays("a.npz", {**good, "time": np.zeros(0)}, spec,
                                         at_least={"T": 1})][:1] == [
        "a.npz: time: must have shape (T,) with T >= 1, got (0,)"]


def test_an_npz_file_that_is_not_one(tmp_path: Path) -> None:
    from brachi.runs.arrays import read_arrays

    path = tmp_path / "first.npz"
    path.write_bytes(b"PK")
    assert problems(read_arrays, path) == [f"{path}: not an npz file of arrays: not a zip "
                                           "archive"]
