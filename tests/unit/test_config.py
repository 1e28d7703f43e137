"""Loading brachi's YAML files: every problem is reported at its exact file:line:col."""

from __future__ import annotations

from pathlib import Path

import pytest

from brachi.config import (
    BehaviourTree,
    ConfigError,
    Problem,
    Scenario,
    load_behaviour,
    load_scenario,
    load_yaml,
    parse_yaml,
)

# Line numbers below refer to these texts; the knot lines have '{' at column 13.
BEHAVIOUR = """\
name: test swing
joint_groups:
  legs:
    hips: [hip_pitch_l, hip_pitch_r]
coordinators:
  locomotion:
    start: 0.0
    behaviours:
      leg swing:
        group: legs
        amplitude: [r_legs]
        timing: t_legs
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 0.5, hips: 0.8}
          - {t: 1.0, hips: 0.0}
    release: free hand
end: 1.5
"""

SCENARIO = """\
name: test scenario
behaviour: ../behaviours/swing.yaml
indices:
  d_hand:
    kind: min_distance
    of: hand_l
    to: target_bar
    target: 0.0
    tolerance: 0.02
learning:
  coefficients: [r_legs, t_legs]
"""

KNOTS = "coordinators.locomotion.behaviours.leg swing.knots"


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def files(tmp_path: Path) -> tuple[Path, Path]:
    """A valid scenario in scenarios/ naming a valid behaviour file in behaviours/."""
    behaviour = write(tmp_path / "behaviours" / "swing.yaml", BEHAVIOUR)
    scenario = write(tmp_path / "scenarios" / "s.yaml", SCENARIO)
    return scenario, behaviour


def problems(call, *args, **kwargs) -> list[str]:
    with pytest.raises(ConfigError) as info:
        call(*args, **kwargs)
    assert str(info.value) == "\n".join(str(p) for p in info.value.problems)
    return [str(p) for p in info.value.problems]


def behaviour_problems(tmp_path: Path, text: str) -> list[str]:
    path = write(tmp_path / "b.yaml", text)
    return [p.removeprefix(f"{path}:") for p in problems(load_behaviour, path)]


def set_problems(files: tuple[Path, Path], *overrides: str) -> list[str]:
    return problems(load_scenario, files[0], list(overrides))


# --------------------------------------------------------------------------- valid files


def test_problem_str() -> None:
    problem = Problem("s.yaml", 3, 5, "ladder.spacing", "must be a number")
    assert str(problem) == "s.yaml:3:5: ladder.spacing: must be a number"
    assert str(ConfigError([problem, problem])).count("\n") == 1


def test_valid_files_load(files: tuple[Path, Path]) -> None:
    scenario, tree = load_scenario(files[0])
    assert isinstance(scenario, Scenario) and isinstance(tree, BehaviourTree)
    assert tree.coefficient_names() == ["r_legs", "t_legs"]
    assert scenario.ladder.spacing == 0.40  # default


def test_behaviour_path_is_relative_to_the_scenario_file(
    files: tuple[Path, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    _, tree = load_scenario(Path("..") / "scenarios" / "s.yaml")
    assert tree.name == "test swing"


def test_errors_in_the_behaviour_file_point_at_it(files: tuple[Path, Path]) -> None:
    scenario, behaviour = files
    write(behaviour, BEHAVIOUR.replace("end: 1.5", "end: 1.5\nextra: 1"))
    assert set_problems(files) == [f"{behaviour}:19:1: extra: unknown key 'extra'"]


def test_missing_behaviour_file_points_at_the_field(files: tuple[Path, Path]) -> None:
    scenario, behaviour = files
    behaviour.unlink()
    assert set_problems(files) == [f"{scenario}:2:12: behaviour: no such file '{behaviour}'"]


def test_a_copied_scenario_reports_its_broken_behaviour_path_with_its_other_errors(
    files: tuple[Path, Path], tmp_path: Path
) -> None:
    """A scenario copied to another folder, its relative `behaviour:` now broken, with a
    schema error too: both are reported at once, in line order."""
    copy = write(tmp_path / "copies" / "deep" / "s.yaml", SCENARIO + "wrong_key: 1\n")
    behaviour = tmp_path / "copies" / "behaviours" / "swing.yaml"
    got = problems(load_scenario, copy)
    assert got[0] == f"{copy}:2:12: behaviour: no such file '{behaviour}'"
    assert len(got) == 2 and "wrong_key" in got[1]


# --------------------------------------------------------------------------- YAML rules


def test_syntax_error() -> None:
    assert problems(parse_yaml, "a: 1\nb: [1, 2\nc: 3\n", "f.yaml") == [
        "f.yaml:3:2: expected ',' or ']', but got ':' (while parsing a flow sequence at line 2)"
    ]


def test_duplicate_key_reports_the_second() -> None:
    text = "ladder:\n  spacing: 0.4\n  height: 2.0\n  spacing: 0.5\n"
    assert problems(parse_yaml, text, "f.yaml") == [
        "f.yaml:4:3: ladder.spacing: duplicate key 'spacing' (first at line 2)"
    ]


@pytest.mark.parametrize("word", ["on", "off", "yes", "No", "ON", "yEs"])
def test_yaml11_booleans_are_errors(word: str) -> None:
    assert problems(parse_yaml, f"a:\n  b: {word}\n", "f.yaml") == [
        f"f.yaml:2:6: a.b: '{word}' is a YAML 1.1 boolean: write true or false, "
        f'or quote it ("{word}") if you mean text'
    ]


def test_quoted_yaml11_booleans_and_true_false() -> None:
    assert parse_yaml("a: 'on'\nb: \"no\"\nc: true\nd: False\n").data == {
        "a": "on", "b": "no", "c": True, "d": False
    }


def test_yaml12_numbers() -> None:
    text = "a: 1e3\nb: 1E-3\nc: .5e2\nd: -2.5\ne: 010\nf: 7\ng: 2003-01-01\nh: ~\n"
    data = parse_yaml(text).data
    assert data == {"a": 1000.0, "b": 0.001, "c": 50.0, "d": -2.5, "e": 10, "f": 7,
                    "g": "2003-01-01", "h": None}
    assert all(isinstance(data[k], float) for k in "abcd")


@pytest.mark.parametrize("text", [".inf", "-.inf", ".NaN", "1e999"])
def test_non_finite_numbers_are_errors(text: str) -> None:
    assert problems(parse_yaml, f"knots:\n  - {{t: {text}}}\n", "f.yaml") == [
        f"f.yaml:2:9: knots.0.t: non-finite number '{text}' is not allowed"
    ]


def test_unsafe_tags_are_errors() -> None:
    assert problems(parse_yaml, "a: !!python/object/apply:os.system [ls]\n", "f.yaml") == [
        "f.yaml:1:4: a: unsupported tag '!!python/object/apply:os.system'"
    ]


def test_alias_limit() -> None:
    ok = "a: &x 1\nb: [" + ", ".join(["*x"] * 100) + "]\n"
    assert parse_yaml(ok).data["b"] == [1] * 100
    assert problems(parse_yaml, ok.replace("]", ", *x]"), "f.yaml") == [
        "f.yaml:2:405: more than 100 aliases"
    ]


def test_alias_expansion_limit() -> None:
    lines = ["l0: &l0 [" + ", ".join(["0"] * 10) + "]"]
    lines += [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]" for i in range(1, 8)]
    (problem,) = problems(parse_yaml, "\n".join(lines) + "\n", "f.yaml")
    assert problem.endswith("aliases expand to over 100000 values")


def test_size_limit(tmp_path: Path) -> None:
    path = write(tmp_path / "big.yaml", "a: " + "x" * 1_000_000 + "\n")
    assert problems(load_yaml, path) == [f"{path}:1:1: file is over 1 MB (1000004 bytes)"]


def test_merge_keys_and_positions() -> None:
    doc = parse_yaml("base: &b {x: 1, z: 2}\nm:\n  <<: *b\n  z: 3\n", "f.yaml")
    assert doc.data["m"] == {"x": 1, "z": 3}
    assert doc.values["m.z"] == ("f.yaml", 4, 6) and doc.keys["m.z"] == ("f.yaml", 4, 3)
    assert doc.values["m.x"] == ("f.yaml", 1, 14)


def test_position_map_has_values_and_keys() -> None:
    doc = parse_yaml(BEHAVIOUR, "b.yaml")
    assert doc.values[f"{KNOTS}.2.t"] == ("b.yaml", 16, 17)
    assert doc.keys[f"{KNOTS}.2.t"] == ("b.yaml", 16, 14)
    assert doc.values["joint_groups.legs.hips.1"] == ("b.yaml", 4, 25)
    assert doc.keys["end"] == ("b.yaml", 18, 1) and doc.values["end"] == ("b.yaml", 18, 6)


# --------------------------------------------------------------------------- models


def test_unknown_key(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("        group: legs", "        group: legs\n        spacin: 1")
    assert behaviour_problems(tmp_path, text) == [
        "11:9: coordinators.locomotion.behaviours.leg swing.spacin: unknown key 'spacin'"
    ]


def test_wrong_type(tmp_path: Path) -> None:
    assert behaviour_problems(tmp_path, BEHAVIOUR.replace("end: 1.5", "end: soon")) == [
        "18:6: end: must be a number, got 'soon'"
    ]


def test_missing_field_points_at_the_nearest_mapping(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("{t: 0.5, hips: 0.8}", "{hips: 0.8}")
    assert behaviour_problems(tmp_path, text) == [f"15:13: {KNOTS}.1.t: field required"]
    assert behaviour_problems(tmp_path, BEHAVIOUR.replace("end: 1.5\n", "")) == [
        "1:1: end: field required"
    ]


def test_knot_times_not_increasing(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("{t: 1.0, hips: 0.0}", "{t: 0.5, hips: 0.0}")
    assert behaviour_problems(tmp_path, text) == [
        f"16:17: {KNOTS}.2.t: knot times must increase (0.5 then 0.5)"
    ]


def test_knot_angle_must_be_a_number(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("hips: 0.8}", "hips: high}")
    assert behaviour_problems(tmp_path, text) == [
        f"15:28: {KNOTS}.1.hips: angle must be a number (rad), got 'high'"
    ]


def test_coordinators_out_of_order(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("end: 1.5", "  second:\n    start: 0.0\n    behaviours:\n"
                             "      again: {group: legs, knots: [{t: 0, hips: 0}, "
                             "{t: 1, hips: 0}]}\nend: 1.5")
    assert behaviour_problems(tmp_path, text) == [
        "19:12: coordinators.second.start: coordinators must start in increasing time order"
        " (0.0 then 0.0)"
    ]


def test_unknown_group_points_at_the_behaviour_field(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("group: legs", "group: arms")
    assert behaviour_problems(tmp_path, text) == [
        "10:16: coordinators.locomotion.behaviours.leg swing.group: no joint group named 'arms'"
    ]


def test_bad_name_key(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("  legs:", "  legs:\n    bad-name: [knee_l]")
    assert behaviour_problems(tmp_path, text) == [
        "4:5: joint_groups.legs.bad-name: 'bad-name' is not a valid name "
        "(letters, digits, '_' and spaces, not starting with a digit)"
    ]


# --------------------------------------------------------------------------- robot checks


def test_unknown_joint_in_a_group(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("hip_pitch_r]", "hip_pich_r]")
    assert behaviour_problems(tmp_path, text) == [
        "4:25: joint_groups.legs.hips.1: unknown joint 'hip_pich_r' (did you mean 'hip_pitch_r'?)"
    ]


def test_unknown_joint_in_posture(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("joint_groups:", "posture: {knee_x: 0.1}\njoint_groups:")
    assert behaviour_problems(tmp_path, text) == [
        "2:11: posture.knee_x: unknown joint 'knee_x' (did you mean 'knee_r'?)"
    ]


def test_knot_angle_out_of_range(tmp_path: Path) -> None:
    text = BEHAVIOUR.replace("hips: 0.8}", "hips: 2.5}")
    assert behaviour_problems(tmp_path, text) == [
        f"15:28: {KNOTS}.1.hips: angle 2.5 rad is outside the range of joint 'hip_pitch_l'"
        " [-1, 2.2] rad"
    ]


def test_unknown_marker_and_coefficient(files: tuple[Path, Path]) -> None:
    scenario, _ = files
    write(scenario, SCENARIO.replace("of: hand_l", "of: hand_x").replace("t_legs]", "t_leg]")
          + "coefficients: {r_arms: 1.2}\n")
    assert set_problems(files) == [
        f"{scenario}:6:9: indices.d_hand.of: unknown marker 'hand_x' (did you mean 'hand_r'?):"
        " use a robot marker, 'cog' or 'com'",
        f"{scenario}:11:26: learning.coefficients.1: no behaviour names coefficient 't_leg'"
        " (did you mean 't_legs'?)",
        f"{scenario}:12:16: coefficients.r_arms: no behaviour names coefficient 'r_arms'"
        " (known: r_legs, t_legs)",
    ]


def test_union_type_errors_are_one_problem(files: tuple[Path, Path]) -> None:
    write(files[0], SCENARIO.replace("of: hand_l", "of: 5"))
    assert set_problems(files) == [
        f"{files[0]}:6:9: indices.d_hand.of: must be text or a list, got 5"
    ]


def test_cog_is_a_valid_index_point(files: tuple[Path, Path]) -> None:
    write(files[0], SCENARIO.replace("of: hand_l", "of: cog"))
    assert load_scenario(files[0])[0].indices["d_hand"].of == "cog"


# --------------------------------------------------------------------------- --set


def test_override_applied(files: tuple[Path, Path]) -> None:
    scenario, _ = load_scenario(
        files[0], ["ladder.spacing=0.42", "robot.mass_scale=1.1", "indices.d_hand.tolerance=3e-2"]
    )
    assert scenario.ladder.spacing == 0.42
    assert scenario.robot.mass_scale == 1.1
    assert scenario.indices["d_hand"].tolerance == 0.03


def test_override_bad_path(files: tuple[Path, Path]) -> None:
    assert set_problems(files, "seed=1", "ladder.spacin=0.42") == [
        "--set:2:8: ladder.spacin: no such key 'spacin' in 'ladder' (did you mean 'spacing'?)"
    ]
    assert set_problems(files, "indices.d_hnd.tolerance=1") == [
        "--set:1:9: indices.d_hnd.tolerance: no such key 'd_hnd' in 'indices'"
        " (did you mean 'd_hand'?)"
    ]


def test_override_bad_type(files: tuple[Path, Path]) -> None:
    assert set_problems(files, "seed=2", "ladder.spacing=wide") == [
        "--set:2:16: ladder.spacing: must be a number, got 'wide'"
    ]
    assert set_problems(files, "ladder.spacing=3.0") == [
        "--set:1:16: ladder.spacing: must be less than or equal to 1, got 3.0"
    ]
    assert set_problems(files, "ladder.target=9") == [
        "--set:1:15: ladder.target: bar 9 does not exist (count 3)"
    ]


def test_override_value_follows_the_yaml_rules(files: tuple[Path, Path]) -> None:
    assert set_problems(files, "robot.free_hand=on") == [
        "--set:1:17: robot.free_hand: 'on' is a YAML 1.1 boolean: write true or false,"
        ' or quote it ("on") if you mean text'
    ]
    assert set_problems(files, "ladder.spacing=[1]") == [
        "--set:1:16: ladder.spacing: VALUE must be a single value"
        " (a number, text, true/false or null)"
    ]


def test_override_creates_a_defaulted_section(files: tuple[Path, Path]) -> None:
    assert set_problems(files, "grip.reach=0.2") == [
        "--set:1:12: grip.reach: must be less than or equal to 0.025, got 0.2"
    ]


def test_override_needs_an_equals_sign(files: tuple[Path, Path]) -> None:
    assert set_problems(files, "ladder.spacing") == [
        "--set:1:1: expected KEY=VALUE, got 'ladder.spacing'"
    ]
