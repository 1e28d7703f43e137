"""``brachi diff`` and the comparison behind it, :mod:`brachi.config.diff`."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from brachi.cli import app
from brachi.config import Knot, load_behaviour
from brachi.config.diff import Change, KnotChange, align_knots, diff_knots, diff_trees

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "behaviours" / "overhand.yaml"
SIDEHAND = ROOT / "behaviours" / "sidehand.yaml"
PARENT = ROOT / "tests" / "data" / "diff" / "parent.yaml"  # frozen: the child's changes stay put
LOCOMOTION = "coordinators.locomotion.behaviours"
runner = CliRunner()

# A child of the over-hand tree with one change of each kind the diff reports.
CHILD = f"""\
extends: {PARENT}
name: child
end: 8.0
joint_groups:
  legs:
    hip_pitch: [hip_pitch_l, hip_pitch_r]
    knee: [knee_l]
coordinators:
  locomotion:
    start: 4.9
    behaviours:
      leg stretch:
        group: legs
        amplitude: [r3, r7]
        timing: t9
        onset: 0.7
        knots:
          - {{t: 0.0, hip_pitch: 0.278, knee: 0.0}}
          - {{t: 0.3, hip_pitch: 1.0, knee: 0.0}}
          - {{t: 0.64, hip_pitch: 1.813, knee: 0.0}}
          - {{t: 2.0, hip_pitch: 0.278, knee: 0.0}}
  settle:
    new: true
    start: 6.9
    behaviours:
      hold yaw:
        group: arm yaws
        knots:
          - {{t: 0.0, yaw: 0.0}}
          - {{t: 1.0, yaw: 0.1}}
"""


@pytest.fixture(scope="module")
def overhand():
    return load_behaviour(OVERHAND)


@pytest.fixture(scope="module")
def parent():
    return load_behaviour(PARENT)


@pytest.fixture
def child(tmp_path: Path) -> Path:
    path = tmp_path / "child.yaml"
    path.write_text(CHILD, encoding="utf-8")
    return path


def invoke(*args: str | os.PathLike[str], columns: int = 80):
    return runner.invoke(app, ["diff", *(os.fspath(a) for a in args)],
                         env={"COLUMNS": str(columns)})


def knots(*rows: tuple[float, float]) -> list[Knot]:
    return [Knot(t=t, yaw=y) for t, y in rows]


# --------------------------------------------------------------------------- the library


def test_sidehand_differs_in_exactly_the_two_redesigned_behaviours(overhand) -> None:
    side = load_behaviour(SIDEHAND)
    result = diff_trees(overhand, side)
    assert [(b.coordinator, b.name, b.status) for b in result.behaviours] == [
        ("locomotion", "body rotation 2", "changed"), ("locomotion", "arm reaching", "changed")]
    assert [c.path for c in result.settings] == ["name", "description"]
    assert result.groups == [] and result.coordinators == [] and not result.same
    for beh in result.behaviours:
        a = overhand.coordinators["locomotion"].behaviours[beh.name]
        b = side.coordinators["locomotion"].behaviours[beh.name]
        assert beh.joints is None  # the same group and coefficients
        onset = [Change("onset", a.onset_time, b.onset_time)] if a.onset_time != b.onset_time \
            else []
        assert beh.fields == onset
        assert beh.knots == diff_knots(a.knots, b.knots) and beh.knots


def test_a_tree_equals_itself(overhand) -> None:
    assert diff_trees(overhand, overhand).same
    assert diff_trees(overhand, load_behaviour(OVERHAND)).same


def test_every_kind_of_change_is_reported(parent, child: Path) -> None:
    result = diff_trees(parent, load_behaviour(child))
    legs_a = {"hip_pitch": ["hip_pitch_l", "hip_pitch_r"], "knee": ["knee_l", "knee_r"]}
    legs_b = {"hip_pitch": ["hip_pitch_l", "hip_pitch_r"], "knee": ["knee_l"]}
    assert result.settings == [Change("name", "overhand", "child"), Change("end", 6.88, 8.0)]
    assert result.groups == [Change("joint_groups.legs", legs_a, legs_b)]
    assert result.coordinators == [
        Change("coordinators.locomotion.start", 4.88, 4.9),
        Change("coordinators.settle", None,
               {"start": 6.9, "release": "none", "behaviours": ["hold yaw"]}),
    ]
    by_name = {b.name: b for b in result.behaviours}
    assert [(b.name, b.status) for b in result.behaviours] == [
        ("leg swing", "changed"), ("leg stretch", "changed"), ("hold yaw", "added")]
    swing = by_name["leg swing"]  # its knots are the same, but its group drives other joints
    assert swing.fields == [] and swing.knots == []
    assert swing.joints == Change("joint_groups.legs", legs_a, legs_b)
    stretch = by_name["leg stretch"]
    assert stretch.fields == [Change("amplitude", ["r3"], ["r3", "r7"]),
                              Change("timing", "t3", "t9"), Change("onset", 0.64, 0.7)]
    assert stretch.knots == [
        KnotChange(None, 1, (None, 0.3), {"hip_pitch": (None, 1.0), "knee": (None, 0.0)}),
        KnotChange(2, None, (1.28, None), {"hip_pitch": (0.151, None), "knee": (0.0, None)}),
    ]
    assert stretch.path == f"{LOCOMOTION}.leg stretch"
    doc = result.as_dict()
    assert json.loads(json.dumps(doc)) == doc
    assert [k["status"] for k in doc["behaviours"][1]["knots"]] == ["added", "removed"]


def test_knots_align_by_time() -> None:
    a = knots((0.0, 0.0), (0.5, 0.2), (1.0, 0.0))
    assert align_knots(a, knots((0.0, 0.0), (0.25, 0.1), (0.5, 0.2), (1.0, 0.0))) == [
        (0, 0), (None, 1), (1, 2), (2, 3)]
    assert align_knots(a, knots((0.0, 0.0), (1.0, 0.0))) == [(0, 0), (1, None), (2, 1)]
    moved = knots((0.0, 0.0), (0.6, 0.2), (1.0, 0.0))  # a knot moved in time: one change
    assert diff_knots(a, moved) == [KnotChange(1, 1, (0.5, 0.6), {})]
    assert diff_knots(a, knots((0.0, 0.0), (0.5, 0.3), (1.0, 0.0))) == [
        KnotChange(1, 1, (0.5, 0.5), {"yaw": (0.2, 0.3)})]
    assert diff_knots(a, a) == []


def test_onset_compares_the_effective_moment(overhand) -> None:
    beh = overhand.coordinators["locomotion"].behaviours["body lift"]  # onset: default 1.0 s
    explicit = beh.model_copy(update={"onset": beh.onset_time})
    coord = overhand.coordinators["locomotion"]
    other = overhand.model_copy(update={"coordinators": {
        **overhand.coordinators, "locomotion": coord.model_copy(update={"behaviours": {
            **coord.behaviours, "body lift": explicit}})}})
    assert diff_trees(overhand, other).same


# --------------------------------------------------------------------------- the command


def test_cli_lists_the_two_redesigned_behaviours() -> None:
    result = invoke(OVERHAND, SIDEHAND, columns=200)  # wide enough for every knot column
    assert result.exit_code == 1, result.output  # as diff(1): they differ
    lines = result.output.splitlines()
    assert "behaviours: 2 changed" in lines
    changed = [line for line in lines if "│ changed │" in line]
    same = [line for line in lines if "│ same " in line]
    assert len(changed) == 2 and len(same) == 4
    assert "body rotation 2" in changed[0] and "arm reaching" in changed[1]
    assert "locomotion / body rotation 2: changed" in result.output
    assert "locomotion / arm reaching: changed" in result.output
    for beh in diff_trees(load_behaviour(OVERHAND), load_behaviour(SIDEHAND)).behaviours:
        for change in beh.knots:  # every changed angle, as the two files write it
            for old, new in change.angles.values():
                if old is not None and new is not None:
                    assert f"{old} -> {new}" in result.output


def test_cli_json_names_exactly_what_changed(child: Path) -> None:
    result = invoke(OVERHAND, SIDEHAND, "--json")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    assert doc["file_a"] == os.fspath(OVERHAND) and doc["file_b"] == os.fspath(SIDEHAND)
    assert doc["a"] == "overhand" and doc["b"] == "sidehand"
    assert [(b["name"], b["status"]) for b in doc["behaviours"]] == [
        ("body rotation 2", "changed"), ("arm reaching", "changed")]
    result = invoke(PARENT, child, "--json")
    assert [b["name"] for b in json.loads(result.stdout)["behaviours"]] == [
        "leg swing", "leg stretch", "hold yaw"]


def test_cli_same_trees_exit_0_and_a_scenario_means_its_tree() -> None:
    result = invoke(OVERHAND, ROOT / "scenarios" / "overhand.yaml")
    assert result.exit_code == 0, result.output
    assert "the same" in result.output
    result = invoke(ROOT / "scenarios" / "overhand.yaml", ROOT / "scenarios" / "sidehand.yaml")
    assert result.exit_code == 1 and "behaviours: 2 changed" in result.output


def test_cli_shows_added_and_removed_knots_and_behaviours(child: Path) -> None:
    result = invoke(PARENT, child)
    assert result.exit_code == 1, result.output
    out = result.output
    assert "behaviours: 2 changed, 1 added" in out
    assert "+ 1" in out and "- 2" in out  # leg stretch's knots: one added, one removed
    assert "timing: t3 -> t9" in out and "onset: 0.64 s -> 0.7 s" in out
    assert "coordinators.settle: added" in out and "end: 6.88 -> 8.0" in out
    back = invoke(child, PARENT)
    assert "1 removed" in back.output


def test_cli_bad_input_exits_2_with_its_place(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"extends: {OVERHAND}\ncoordinators:\n  locomotoin: {{start: 5.0}}\n")
    result = invoke(OVERHAND, bad)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{bad}:3:3: coordinators.locomotoin: no coordinator "
                                    "'locomotoin'")
    assert "Traceback" not in result.output
