"""JSON Schemas of brachi's YAML files (behaviour, scenario, sweep), for editors that complete
and check keys as you type.

The schemas come from the pydantic models (:mod:`brachi.config.models`), so they say what the
models say: every key, its type, range, default and description with units. Two things the
models cannot say are added here:

- a behaviour file may instead ``extends`` another (:mod:`brachi.config.extends`): then every
  key is optional, a coordinator gives only what it changes, and a coordinator or behaviour
  the parent lacks says ``new: true`` (and a new coordinator is complete);
- a knot's channel angles (any key besides ``t``) are numbers in rad.

The schemas are JSON Schema draft-07, the newest draft the YAML language server (VS Code's
YAML extension, and other editors using it) validates with. They are committed under
``schemas/``; each shipped YAML names its schema in a first line
``# yaml-language-server: $schema=../schemas/<kind>.schema.json``, which the server reads.
Cross-file checks (joint names and ranges, markers, coefficients) stay with ``brachi check``.
"""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from brachi.config.models import BehaviourTree, Scenario

__all__ = [
    "DRAFT",
    "KINDS",
    "behaviour_schema",
    "modeline",
    "scenario_schema",
    "sweep_schema",
    "schema_file",
    "schema_text",
    "schemas",
    "stale_schemas",
    "write_schemas",
]

DRAFT = "http://json-schema.org/draft-07/schema#"  # what the YAML language server reads
MODELINE = "# yaml-language-server: $schema="


def _model_schema(model: type[BaseModel]) -> dict[str, Any]:
    """The model's schema by alias in draft-07 form (the newest the YAML language server
    validates with), tidied: names as ``propertyNames``, no property titles."""
    schema = model.model_json_schema(by_alias=True, ref_template="#/definitions/{model}")
    if "$defs" in schema:
        schema["definitions"] = schema.pop("$defs")
    return _tidy(schema)


def _tidy(node: Any) -> Any:
    """A copy of ``node`` where each ``dict[Name, X]`` (pydantic: one ``patternProperties``
    entry) becomes ``propertyNames`` plus ``additionalProperties: X``, so a key that is not a
    valid name is an error (as in the models) and editors offer X under any key; and where
    the titles pydantic makes of field names ("T", "Joint Groups") are dropped; tuples take
    draft-07's list of ``items``."""
    if isinstance(node, list):
        return [_tidy(v) for v in node]
    if not isinstance(node, dict):
        return node
    out = {key: _tidy(value) for key, value in node.items()}
    if "prefixItems" in out:  # a tuple: draft-07 says it with a list of items
        out["items"] = out.pop("prefixItems")
    for prop in (out.get("properties") or {}).values():
        prop.pop("title", None)
    patterns = out.get("patternProperties")
    if isinstance(patterns, dict) and len(patterns) == 1:
        ((pattern, value),) = patterns.items()
        del out["patternProperties"]
        out["propertyNames"] = {**out.get("propertyNames", {}), "pattern": pattern}
        out["additionalProperties"] = value
    return out


def behaviour_schema() -> dict[str, Any]:
    """The schema of a behaviour file: a complete tree, or one that ``extends`` another."""
    tree = _model_schema(BehaviourTree)
    defs = tree.pop("definitions")
    defs["Knot"]["additionalProperties"] = {
        "type": "number",
        "description": "the angle of this channel of the behaviour's joint group, rad",
    }
    new = {"type": "boolean", "description": "true: this name is not in the parent file and is "
           "added (a behaviour after the coordinator's others, a coordinator after the last)"}
    behaviour = copy.deepcopy(defs["Behaviour"])
    behaviour["properties"]["new"] = new
    behaviour["description"] += (" In a file that extends another: replaces the parent's "
                                 "behaviour of this name whole, or is added with 'new: true'.")
    patch = copy.deepcopy(defs["Coordinator"])
    patch.pop("required")
    patch["properties"]["new"] = new
    patch["properties"]["behaviours"]["additionalProperties"] = {
        "$ref": "#/definitions/ExtendingBehaviour"}
    patch["description"] += (" In a file that extends another: only what changes (start, "
                             "release, behaviours by name); a new coordinator ('new: true') is "
                             "complete and its behaviours need no 'new'.")
    patch["if"] = {"properties": {"new": {"const": True}}, "required": ["new"]}
    patch["then"] = {
        "required": defs["Coordinator"]["required"],
        "properties": {"behaviours": {"additionalProperties": {"$ref": "#/definitions/Behaviour"}}},
    }
    extending = copy.deepcopy(tree)
    extending.pop("required")
    extending["title"] = "ExtendingBehaviourTree"
    extending["description"] = ("A behaviour file that starts from another: name, description "
                                "and end replace the parent's; posture and joint_groups entries "
                                "replace or add; coordinators give only what they change.")
    extending["properties"] = {
        "extends": {"type": "string", "minLength": 1, "description": "path of the parent "
                    "behaviour file, relative to this file"},
        **extending["properties"],
    }
    extending["properties"]["coordinators"].pop("minProperties", None)
    extending["properties"]["coordinators"]["additionalProperties"] = {
        "$ref": "#/definitions/ExtendingCoordinator"}
    extending["required"] = ["extends"]
    defs.update(ExtendingBehaviour=behaviour, ExtendingCoordinator=patch,
                BehaviourTree=tree, ExtendingBehaviourTree=extending)
    return {
        "$schema": DRAFT,
        "title": "brachi behaviour file",
        "description": tree["description"] + " Or, with 'extends', a file that redefines a few "
        "parts of another. Times in s, angles in rad.",
        "type": "object",
        "if": {"required": ["extends"]},
        "then": {"$ref": "#/definitions/ExtendingBehaviourTree"},
        "else": {"$ref": "#/definitions/BehaviourTree"},
        "definitions": dict(sorted(defs.items())),
    }


def scenario_schema() -> dict[str, Any]:
    """The schema of a scenario file."""
    schema = _model_schema(Scenario)
    return {"$schema": DRAFT, "title": "brachi scenario file", **schema}


# Units the sweep model's descriptions leave out (appended; text for a missing description).
# They belong in brachi/config/sweep.py's Field descriptions, where they can move.
_SWEEP_UNITS = {
    ("properties", "description"): "free text for people (no unit)",
    ("definitions", "Range", "properties", "start"): " (in the unit of the axis's scenario key)",
    ("definitions", "Range", "properties", "stop"): " (in the unit of the axis's scenario key)",
    ("properties", "axes"): " (each value in the unit of its scenario key)",
    ("properties", "seeds"): " (a number of learn runs)",
    ("properties", "seed"): " (a whole number, no unit)",
}


def sweep_schema() -> dict[str, Any]:
    """The schema of a sweep file (``brachi sweep``)."""
    from brachi.config.sweep import SweepSpec

    schema = _model_schema(SweepSpec)
    for path, text in _SWEEP_UNITS.items():
        node = schema
        for key in path:
            node = node[key]
        have = node.get("description", "")
        if not have or not have.endswith(text):
            node["description"] = have + text if have else text.strip()
    return {"$schema": DRAFT, "title": "brachi sweep file", **schema}


# kind -> schema builder. A new kind of file is one entry here, its committed
# schemas/<kind>.schema.json (`brachi schema`) and the modeline in its shipped files.
KINDS: dict[str, Callable[[], dict[str, Any]]] = {
    "behaviour": behaviour_schema,
    "scenario": scenario_schema,
    "sweep": sweep_schema,
}


def schemas() -> dict[str, dict[str, Any]]:
    """Kind (``behaviour``, ``scenario``, ``sweep``) -> its JSON Schema."""
    return {kind: build() for kind, build in KINDS.items()}


def schema_file(kind: str) -> str:
    """The file name of a kind's schema: ``<kind>.schema.json``."""
    return f"{kind}.schema.json"


def schema_text(schema: dict[str, Any]) -> str:
    """The schema as its committed file holds it: JSON, 2-space indent, final newline."""
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"


def write_schemas(out: str | os.PathLike[str]) -> list[Path]:
    """Write ``<kind>.schema.json`` for every kind into the folder ``out`` (made if needed);
    returns the paths written."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for kind, schema in schemas().items():
        path = folder / schema_file(kind)
        path.write_text(schema_text(schema), encoding="utf-8")
        written.append(path)
    return written


def stale_schemas(folder: str | os.PathLike[str]) -> list[Path]:
    """The schema files in ``folder`` that are missing or differ from the models' schemas."""
    stale = []
    for kind, schema in schemas().items():
        path = Path(folder) / schema_file(kind)
        if not path.is_file() or path.read_text(encoding="utf-8") != schema_text(schema):
            stale.append(path)
    return stale


def modeline(kind: str, yaml_file: str | os.PathLike[str],
             folder: str | os.PathLike[str]) -> str:
    """The first line that points ``yaml_file`` at the schema of ``kind`` kept in ``folder``
    (a path relative to the YAML file, with forward slashes)."""
    target = Path(folder) / schema_file(kind)
    rel = os.path.relpath(target, Path(yaml_file).parent)
    return MODELINE + rel.replace(os.sep, "/")
