"""``extends``: a behaviour file that redefines parts of another, and where each part is from."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from brachi.cli import app
from brachi.config import (
    ConfigError,
    Origin,
    load_behaviour,
    load_behaviour_with_origins,
    load_scenario,
)

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = (ROOT / "behaviours" / "overhand.yaml").read_text()
BEHAVIOURS = "coordinators.locomotion.behaviours"
WIDE = {"COLUMNS": "200"}  # one tree line per part

# A redefined arm reaching (line numbers below refer to this text).
CHILD = """\
extends: ../behaviours/overhand.yaml
name: reach higher
coordinators:
  locomotion:
    behaviours:
      arm reaching:
        group: free arm
        amplitude: [r6]
        timing: t6
        knots:
          - {t: 0.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
          - {t: 1.0, shoulder_pitch: 0.6, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.2}
          - {t: 2.0, shoulder_pitch: 0.0, shoulder_roll: 0.0, shoulder_yaw: 0.0, elbow: 0.0}
"""


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def parent(tmp_path: Path) -> Path:
    """A copy of the shipped over-hand tree in tmp/behaviours/."""
    return write(tmp_path / "behaviours" / "overhand.yaml", OVERHAND)


def problems(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_behaviour(path)
    return [str(p) for p in info.value.problems]


# --------------------------------------------------------------------------- resolving


def test_child_in_another_folder_inherits_all_but_what_it_redefines(
    parent: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    child = write(tmp_path / "variants" / "reach.yaml", CHILD)
    elsewhere = tmp_path / "somewhere" / "else"
    elsewhere.mkdir(parents=True)
    monkeypatch.chdir(elsewhere)  # the path is relative to the child, not to the cwd
    tree = load_behaviour(Path("..") / ".." / "variants" / "reach.yaml")
    base = load_behaviour(parent)
    assert tree.name == "reach higher" and base.name == "overhand"
    assert tree.end == base.end and tree.joint_groups == base.joint_groups
    assert list(tree.coordinators) == list(base.coordinators)
    assert tree.coordinators["preliminary swing"] == base.coordinators["preliminary swing"]
    mine, theirs = tree.coordinators["locomotion"], base.coordinators["locomotion"]
    assert (mine.start, mine.release) == (theirs.start, theirs.release)
    assert list(mine.behaviours) == list(theirs.behaviours)  # order kept
    for name in ["leg stretch", "body rotation 2", "body lift"]:
        assert mine.behaviours[name] == theirs.behaviours[name]
    reach = mine.behaviours["arm reaching"]
    assert reach != theirs.behaviours["arm reaching"]
    assert [k.t for k in reach.knots] == [0.0, 1.0, 2.0]
    assert reach.knots[1].angles["shoulder_pitch"] == 0.6
    assert tree.coefficient_names() == base.coefficient_names()
    assert child.exists()


def test_scenario_naming_a_child(parent: Path, tmp_path: Path) -> None:
    write(tmp_path / "variants" / "reach.yaml", CHILD)
    text = (ROOT / "scenarios" / "overhand.yaml").read_text()
    scenario = write(tmp_path / "scenarios" / "reach.yaml",
                     text.replace("../behaviours/overhand.yaml", "../variants/reach.yaml"))
    _, tree = load_scenario(scenario, ["ladder.spacing=0.42"])
    assert tree.name == "reach higher"


def test_overrides_of_timing_posture_groups_and_new_parts(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "behaviours" / "kid.yaml", """\
extends: overhand.yaml
description: later locomotion, a bent knee, a new hip wiggle
end: 7.0
posture: {knee_l: 0.1, knee_r: 0.1}
joint_groups:
  supporting yaw: {yaw: [shoulder_yaw_r, hip_yaw_r]}
  hip roll: {roll: [hip_roll_r]}
coordinators:
  locomotion:
    start: 5.0
    behaviours:
      wiggle:
        new: true
        group: hip roll
        knots: [{t: 0, roll: 0}, {t: 1, roll: 0.1}]
  settle:
    new: true
    start: 6.5
    behaviours:
      stay: {group: legs, knots: [{t: 0, hip_pitch: 0, knee: 0}, {t: 0.5, hip_pitch: 0, knee: 0}]}
""")
    tree = load_behaviour(child)
    assert tree.name == "overhand" and tree.end == 7.0
    assert tree.posture == {"knee_l": 0.1, "knee_r": 0.1}
    assert tree.joint_groups["supporting yaw"] == {"yaw": ["shoulder_yaw_r", "hip_yaw_r"]}
    assert tree.joint_groups["legs"] == load_behaviour(parent).joint_groups["legs"]
    assert list(tree.coordinators) == ["preliminary swing", "locomotion", "settle"]
    assert tree.coordinators["locomotion"].start == 5.0
    assert tree.coordinators["locomotion"].release == "free hand"
    assert list(tree.coordinators["locomotion"].behaviours)[-1] == "wiggle"
    assert tree.windows()["locomotion"] == (5.0, 6.5)


def test_grandparent_chain(parent: Path, tmp_path: Path) -> None:
    write(tmp_path / "variants" / "reach.yaml", CHILD)
    grandchild = write(tmp_path / "more" / "later.yaml",
                       "extends: ../variants/reach.yaml\ncoordinators:\n  locomotion:\n"
                       "    start: 4.9\n")
    tree, origins = load_behaviour_with_origins(grandchild)
    assert tree.name == "reach higher" and tree.coordinators["locomotion"].start == 4.9
    assert origins[f"{BEHAVIOURS}.arm reaching"].file == str(tmp_path / "variants" / "reach.yaml")
    assert origins[f"{BEHAVIOURS}.body lift"].file == str(parent)
    assert origins["coordinators.locomotion.start"] == Origin(str(grandchild), 4, 5, str(parent))


# --------------------------------------------------------------------------- errors


def test_override_of_a_missing_behaviour_is_an_error_at_its_line(
    parent: Path, tmp_path: Path
) -> None:
    child = write(tmp_path / "behaviours" / "sidehand.yaml",
                  CHILD.replace("../behaviours/overhand.yaml", "overhand.yaml")
                  .replace("arm reaching:", "arm reching:"))
    assert problems(child) == [
        f"{child}:6:7: {BEHAVIOURS}.arm reching: no behaviour 'arm reching' in overhand.yaml to "
        "redefine (did you mean 'arm reaching'?); to add one, give it 'new: true'"
    ]


def test_override_of_a_missing_coordinator_is_an_error_at_its_line(
    parent: Path, tmp_path: Path
) -> None:
    child = write(tmp_path / "variants" / "kid.yaml",
                  CHILD.replace("  locomotion:", "  locomotor:"))
    assert problems(child) == [
        f"{child}:4:3: coordinators.locomotor: no coordinator 'locomotor' in "
        "../behaviours/overhand.yaml to redefine (did you mean 'locomotion'?); to add one, give "
        "it 'new: true'"
    ]


def test_cycles_are_errors(tmp_path: Path) -> None:
    a = write(tmp_path / "a.yaml", "extends: sub/b.yaml\nname: a\n")
    b = write(tmp_path / "sub" / "b.yaml", "name: b\nextends: ../a.yaml\n")
    assert problems(a) == [f"{b}:2:10: extends: cycle: ../a.yaml extends b.yaml extends "
                           "../a.yaml"]
    assert problems(b) == [f"{a}:1:10: extends: cycle: sub/b.yaml extends a.yaml extends "
                           "sub/b.yaml"]
    me = write(tmp_path / "me.yaml", "extends: me.yaml\n")
    assert problems(me) == [f"{me}:1:10: extends: cycle: me.yaml extends me.yaml"]


def test_errors_in_the_parent_point_at_the_parent(parent: Path, tmp_path: Path) -> None:
    write(parent, OVERHAND.replace("end: 6.88", "end: 6.88\nspeed: 2"))
    child = write(tmp_path / "variants" / "reach.yaml", CHILD)
    line = OVERHAND.splitlines().index("end: 6.88") + 2
    assert problems(child) == [f"{parent}:{line}:1: speed: unknown key 'speed'"]


def test_errors_in_a_redefined_behaviour_point_at_the_child(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "variants" / "reach.yaml",
                  CHILD.replace("{t: 2.0, shoulder_pitch", "{t: 0.5, shoulder_pitch")
                  .replace("shoulder_pitch: 0.6", "shoulder_pitch: 9.0"))
    assert problems(child) == [
        f"{child}:13:17: {BEHAVIOURS}.arm reaching.knots.2.t: knot times must increase "
        "(1.0 then 0.5)"
    ]
    write(child, CHILD.replace("shoulder_pitch: 0.6", "shoulder_pitch: 9.0"))
    (message,) = problems(child)
    assert message.startswith(f"{child}:12:38: {BEHAVIOURS}.arm reaching.knots.1.shoulder_pitch: "
                              "angle 9 rad is outside the range of joint 'shoulder_pitch_l'")


def test_new_marks_only_new_parts(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "behaviours" / "kid.yaml",
                  CHILD.replace("../behaviours/", "").replace("        group: free arm",
                                                              "        new: true\n"
                                                              "        group: free arm"))
    assert problems(child) == [
        f"{child}:6:7: {BEHAVIOURS}.arm reaching: behaviour 'arm reaching' is already in "
        "overhand.yaml: remove 'new: true' to redefine it"
    ]


def test_an_added_group_nothing_uses_is_an_error(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "behaviours" / "kid.yaml",
                  "extends: overhand.yaml\njoint_groups:\n  fre arm: {elbow: [elbow_l]}\n")
    assert problems(child) == [
        f"{child}:3:3: joint_groups.fre arm: joint group 'fre arm' is not in overhand.yaml and no "
        "behaviour uses it (did you mean 'free arm'?)"
    ]


def test_missing_parent(tmp_path: Path) -> None:
    child = write(tmp_path / "kid.yaml", "extends: ../nowhere/overhand.yaml\n")
    assert problems(child) == [
        f"{child}:1:10: extends: no such file '{tmp_path.parent / 'nowhere' / 'overhand.yaml'}'"
    ]


# --------------------------------------------------------------------------- origins and tree


def test_origins_say_what_is_inherited_and_what_redefined(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "variants" / "reach.yaml", CHILD)
    _, origins = load_behaviour_with_origins(child)
    mine, theirs = str(child), str(parent)
    assert origins[f"{BEHAVIOURS}.arm reaching"] == Origin(mine, 6, 7, theirs)
    assert origins["name"] == Origin(mine, 2, 1, theirs)
    line = next(n for n, text in enumerate(OVERHAND.splitlines(), 1)
                if text.startswith("      body lift:"))
    assert origins[f"{BEHAVIOURS}.body lift"] == Origin(theirs, line, 7, None)
    inherited = {p for p, o in origins.items() if o.file == theirs}
    assert {p for p in origins if p not in inherited} == {"name", f"{BEHAVIOURS}.arm reaching"}
    assert {"end", "joint_groups.free arm", "coordinators.locomotion.start"} <= inherited
    _, alone = load_behaviour_with_origins(parent)
    assert all(o.file == theirs and o.redefines is None for o in alone.values())


def test_tree_marks_inherited_and_redefined_parts(parent: Path, tmp_path: Path) -> None:
    child = write(tmp_path / "behaviours" / "reach.yaml",
                  CHILD.replace("../behaviours/", "") + "  settle:\n    new: true\n    start: 6.8\n"
                  "    behaviours:\n      stay: {group: legs, knots: [{t: 0, hip_pitch: 0, knee: 0}"
                  ", {t: 0.5, hip_pitch: 0, knee: 0}]}\nend: 7.0\n")
    result = CliRunner().invoke(app, ["tree", os.fspath(child)], env=WIDE)
    assert result.exit_code == 0, result.output
    lines = {line.strip(" │├└─"): line for line in result.stdout.splitlines()}

    def mark(start: str) -> str:
        (line,) = [text for text in lines if text.startswith(start)]
        return line.rpartition("  (")[2].rstrip(")")

    assert mark("arm reaching") == "redefined in reach.yaml"
    for name in ["leg stretch", "body rotation 2", "body lift", "leg swing"]:
        assert mark(name) == "inherited from overhand.yaml"
    assert mark("stay") == "new in reach.yaml"
    assert mark("settle") == "new in reach.yaml"
    assert mark("locomotion") == "inherited from overhand.yaml"
    assert mark("joints: shoulder_pitch -> shoulder_pitch_l") == "inherited from overhand.yaml"
    plain = CliRunner().invoke(app, ["tree", os.fspath(parent)], env=WIDE)
    assert plain.exit_code == 0 and "inherited" not in plain.stdout and "redefined" not in \
        plain.stdout
