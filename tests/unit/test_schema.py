"""JSON Schemas for editors (``brachi schema``), shell completion and every command's example."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import jsonschema
import pytest
import typer
import yaml

from brachi.cli import app
from brachi.config import ConfigError, load_behaviour, load_yaml
from brachi.config.schema import KINDS, modeline, schema_file, schema_text, schemas

ROOT = Path(__file__).resolve().parents[2]
SCHEMAS = ROOT / "schemas"
# shipped YAML folder -> the kind of file it holds
SHIPPED_KINDS = {"behaviours": "behaviour", "scenarios": "scenario", "scenarios/sweeps": "sweep"}
SHIPPED = sorted((path, kind) for folder, kind in SHIPPED_KINDS.items()
                 for path in (ROOT / folder).glob("*.yaml"))
OVERHAND = ROOT / "behaviours" / "overhand.yaml"

# a number's description must name its unit, or say it has none
UNIT = re.compile(r"\b(s|m|rad|Hz|N|kg|m/s)\b|dimensionless|no unit|number of|index of|"
                  r"unit of|m or rad")


@pytest.fixture(scope="module")
def generated() -> dict[str, dict]:
    return schemas()


def validator(schema: dict) -> jsonschema.Draft7Validator:
    return jsonschema.Draft7Validator(schema)


def errors(schema: dict, data: object) -> list[str]:
    return sorted(e.message for e in validator(schema).iter_errors(data))


# --------------------------------------------------------------------------- committed files


def test_the_committed_schemas_are_current(generated: dict[str, dict]) -> None:
    assert set(generated) == set(KINDS) >= {"behaviour", "scenario"}
    for kind, schema in generated.items():
        path = SCHEMAS / schema_file(kind)
        assert path.is_file(), f"{path} is missing: run `brachi schema`"
        assert path.read_text(encoding="utf-8") == schema_text(schema), (
            f"{path} is stale: the models changed; run `brachi schema` and commit the result")


def test_the_schemas_are_valid_json_schemas(generated: dict[str, dict]) -> None:
    for schema in generated.values():
        jsonschema.Draft7Validator.check_schema(schema)


@pytest.mark.parametrize(("path", "kind"), SHIPPED, ids=lambda v: getattr(v, "name", v))
def test_every_shipped_yaml_names_its_schema_and_passes_it(
        path: Path, kind: str, generated: dict[str, dict]) -> None:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first == modeline(kind, path, SCHEMAS)
    named = (path.parent / first.partition("$schema=")[2]).resolve()
    assert named == (SCHEMAS / schema_file(kind)).resolve() and named.is_file()
    assert errors(generated[kind], load_yaml(path).data) == []


def test_shipped_files_cover_every_kind() -> None:
    assert {kind for _, kind in SHIPPED} == set(KINDS)
    assert len([p for p, k in SHIPPED if k == "behaviour"]) >= 2


def test_modeline_is_relative_to_the_yaml_file(tmp_path: Path) -> None:
    assert modeline("sweep", tmp_path / "a" / "b" / "s.yaml", tmp_path / "schemas") == (
        "# yaml-language-server: $schema=../../schemas/sweep.schema.json")


# --------------------------------------------------------------------------- descriptions


def _properties(node: object, where: str = ""):
    """(path, property schema) of every field anywhere in a schema (not the constraints
    of if/then/else, which name fields described elsewhere)."""
    if isinstance(node, dict):
        for name, prop in (node.get("properties") or {}).items():
            yield f"{where}.{name}", prop
        for key, value in node.items():
            if key not in ("if", "then", "else"):
                yield from _properties(value, f"{where}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _properties(value, f"{where}[{i}]")


def _numeric(prop: dict) -> bool:
    if prop.get("type") in ("number", "integer"):
        return True
    inner = [*prop.get("anyOf", [])]
    items = prop.get("items")
    inner += items if isinstance(items, list) else [items]
    if isinstance(prop.get("additionalProperties"), dict):
        inner.append(prop["additionalProperties"])
    return any(isinstance(p, dict) and _numeric(p) for p in inner)


def test_every_field_has_a_description_and_every_number_its_unit(
        generated: dict[str, dict]) -> None:
    missing, unitless = [], []
    for kind, schema in generated.items():
        for path, prop in _properties(schema):
            text = prop.get("description", "")
            if not text.strip():
                missing.append(f"{kind}{path}")
            elif _numeric(prop) and not UNIT.search(text):
                unitless.append(f"{kind}{path}: {text}")
    assert missing == []
    assert unitless == []


def test_descriptions_reach_the_editor(generated: dict[str, dict]) -> None:
    tree = generated["behaviour"]["definitions"]["BehaviourTree"]["properties"]
    assert "s" in tree["end"]["description"].split(":")[0]
    knot = generated["behaviour"]["definitions"]["Knot"]
    assert knot["additionalProperties"] == {
        "type": "number", "description": "the angle of this channel of the behaviour's joint "
        "group, rad"}
    ladder = generated["scenario"]["definitions"]["LadderSpec"]["properties"]
    assert ladder["spacing"]["default"] == 0.40 and "m" in ladder["spacing"]["description"]


# --------------------------------------------------------------------------- what it accepts


GOOD_CHILD = {"extends": str(OVERHAND), "name": "kid"}
KNOTS = [{"t": 0.0, "yaw": 0.0}, {"t": 1.0, "yaw": 0.1}]
ARM = [{"t": 0.0, "shoulder_pitch": 0.0, "shoulder_roll": 0.0, "elbow": 0.0},
       {"t": 1.0, "shoulder_pitch": 0.1, "shoulder_roll": 0.0, "elbow": 0.2}]
CASES = [
    ("only a name", GOOD_CHILD, True),
    ("a redefined start", {**GOOD_CHILD, "coordinators": {"locomotion": {"start": 4.9}}}, True),
    ("a new behaviour", {**GOOD_CHILD, "coordinators": {"preliminary swing": {"behaviours": {
        "pull": {"new": True, "group": "supporting arm", "knots": ARM}}}}}, True),
    ("a new coordinator", {**GOOD_CHILD, "end": 8.0, "coordinators": {"settle": {
        "new": True, "start": 6.9, "behaviours": {"turn": {"group": "arm yaws",
                                                           "knots": KNOTS}}}}}, True),
    ("a new coordinator without start", {**GOOD_CHILD, "coordinators": {"settle": {
        "new": True, "behaviours": {"turn": {"group": "arm yaws", "knots": KNOTS}}}}}, False),
    ("'new' inside a new coordinator", {**GOOD_CHILD, "coordinators": {"settle": {
        "new": True, "start": 6.9, "behaviours": {"turn": {"new": True, "group": "arm yaws",
                                                           "knots": KNOTS}}}}}, False),
    ("a misspelt key", {**GOOD_CHILD, "coordinators": {"locomotion": {"strat": 4.9}}}, False),
    ("an angle as text", {**GOOD_CHILD, "coordinators": {"preliminary swing": {"behaviours": {
        "turn": {"new": True, "group": "supporting yaw",
                 "knots": [{"t": 0.0, "yaw": "0.1"}, {"t": 1.0, "yaw": 0.1}]}}}}}, False),
    ("a negative end", {**GOOD_CHILD, "end": -1.0}, False),
    ("a bad group name", {**GOOD_CHILD, "joint_groups": {"9 legs": {"hip": ["hip_pitch_l"]}}},
     False),
]


@pytest.mark.parametrize(("label", "data", "valid"), CASES, ids=[c[0] for c in CASES])
def test_the_behaviour_schema_agrees_with_the_loader(label: str, data: dict, valid: bool,
                                                     tmp_path: Path,
                                                     generated: dict[str, dict]) -> None:
    path = tmp_path / "kid.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    try:
        load_behaviour(path)
        loads = True
    except ConfigError:
        loads = False
    assert loads is valid, label
    assert (errors(generated["behaviour"], data) == []) is valid, label


def test_a_complete_behaviour_file_needs_its_required_keys(generated: dict[str, dict]) -> None:
    full = load_yaml(OVERHAND).data
    assert errors(generated["behaviour"], full) == []
    del full["end"]
    assert errors(generated["behaviour"], full) == ["'end' is a required property"]
    full["extends"] = "x.yaml"  # but a file that extends another needs none
    assert errors(generated["behaviour"], full) == []


def test_the_scenario_schema_rejects_what_the_model_does(generated: dict[str, dict]) -> None:
    data = load_yaml(ROOT / "scenarios" / "overhand.yaml").data
    data["ladder"]["spacng"] = 0.4
    data["indices"]["d_hand"]["kind"] = "distance"
    data["seed"] = 1.5
    assert errors(generated["scenario"], data) == [
        "'distance' is not one of ['min_distance', 'angle', 'deviation', 'speed', "
        "'normal_angle']",
        "1.5 is not of type 'integer'",
        "Additional properties are not allowed ('spacng' was unexpected)",
    ]


# --------------------------------------------------------------------------- brachi schema


def test_schema_command_writes_the_committed_files(invoke, tmp_path: Path) -> None:
    out = tmp_path / "schemas"
    result = invoke(*["schema", "--out", os.fspath(out)])
    assert result.exit_code == 0, result.output
    for kind in KINDS:
        written = out / schema_file(kind)
        assert f"wrote {written}" in result.output
        assert written.read_text() == (SCHEMAS / schema_file(kind)).read_text()
        json.loads(written.read_text())
    result = invoke(*["schema", "--out", os.fspath(out), "--check"])
    assert result.exit_code == 0, result.output
    (out / "scenario.schema.json").write_text("{}\n")
    result = invoke(*["schema", "--out", os.fspath(out), "--check"])
    assert result.exit_code == 1
    assert f"stale: {out / 'scenario.schema.json'}" in result.stderr
    assert not (tmp_path / "empty").exists()
    result = invoke(*["schema", "--out", os.fspath(tmp_path / "empty"), "--check"])
    assert result.exit_code == 1 and not (tmp_path / "empty").exists()


# --------------------------------------------------------------------------- completion, help


def _commands() -> list[str]:
    return sorted(typer.main.get_command(app).commands)  # type: ignore[attr-defined]


def test_completion_can_be_installed(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    # typer takes the shell from the process tree when it can; CI's has none, so name it
    monkeypatch.setenv("_TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION", "1")
    result = invoke(*["--help"])
    assert result.exit_code == 0
    assert "--install-completion" in result.output and "--show-completion" in result.output
    result = invoke(*["--show-completion", "bash"])
    assert result.exit_code == 0, result.output
    assert "_BRACHI_COMPLETE=complete_bash" in result.output


def test_completion_offers_commands_and_options(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("_BRACHI_COMPLETE", "complete_bash")
    monkeypatch.setenv("COMP_WORDS", "brachi di")
    monkeypatch.setenv("COMP_CWORD", "1")
    result = invoke(prog_name="brachi")
    assert result.output.split() == ["diff"]
    monkeypatch.setenv("COMP_WORDS", "brachi view --sp")
    monkeypatch.setenv("COMP_CWORD", "2")
    result = invoke(prog_name="brachi")
    assert result.output.split() == ["--speed"]


def test_every_command_help_has_an_example(invoke) -> None:
    commands = _commands()
    assert {"learn", "trial", "replay", "report", "compare", "schema", "view", "diff"} <= set(
        commands)
    for name in commands:
        result = invoke(*[name, "--help"])
        assert result.exit_code == 0, (name, result.output)
        assert re.search(rf"Example: brachi {name}\b", result.output), name
