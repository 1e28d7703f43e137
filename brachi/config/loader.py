"""Load brachi's YAML files and report every problem at its file, line and column.

Reading is :mod:`brachi.config.yamldoc` (the safe YAML dialect and its positions); a behaviour
file's ``extends`` is resolved by :mod:`brachi.config.extends`; the data meets the models in
:mod:`brachi.config.validation`, the robot and the scenario's cross-field rules in
:mod:`brachi.config.checks`, and the ``--set`` overrides in :mod:`brachi.config.overrides`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from brachi.assets import scenario_file
from brachi.config.checks import check_behaviour, check_runnable, check_scenario
from brachi.config.errors import ConfigError, Problem
from brachi.config.extends import Origin, merge, origins_of, parent_of
from brachi.config.ladder_file import load_ladder, on_ladder
from brachi.config.models import BehaviourTree, Scenario
from brachi.config.overrides import SET, apply_overrides, regroup_overrides
from brachi.config.tree import timing_names
from brachi.config.validation import error_message, validate_model
from brachi.config.yamldoc import (
    MAX_ALIASES,
    MAX_BYTES,
    Document,
    Mark,
    load_yaml,
    not_a_file,
    parse_yaml,
    raise_problems,
)

__all__ = [
    "MAX_ALIASES",
    "MAX_BYTES",
    "SET",
    "Document",
    "Mark",
    "apply_overrides",
    "check_behaviour",
    "check_runnable",
    "check_scenario",
    "error_message",
    "load_behaviour",
    "load_behaviour_with_origins",
    "load_ladder",
    "load_scenario",
    "load_yaml",
    "parse_yaml",
    "regroup_overrides",
    "timing_names",
    "validate_model",
]


def _resolve(path: str, stack: tuple[str, ...] = ()) -> tuple[
        Document, BehaviourTree, dict[str, Origin]]:
    """A behaviour file with its ``extends`` chain resolved: the merged document (positions
    in whichever file each value came from), the validated tree and the origins."""
    doc = load_yaml(path)
    parent = parent_of(doc, stack)
    if parent is None:
        origins = origins_of(doc)
    else:
        raise_problems(_not_behaviour(doc, parent))
        parent_doc, _, parent_origins = _resolve(parent, (*stack, doc.file))
        child = doc.file
        doc, origins = merge(parent_doc, parent_origins, doc)
        try:
            tree = validate_model(BehaviourTree, doc)
            raise_problems(check_behaviour(tree, doc))
        except ConfigError as err:
            raise ConfigError(_blame_child(err.problems, doc, origins, child)) from None
        return doc, tree, origins
    tree = validate_model(BehaviourTree, doc)
    raise_problems(check_behaviour(tree, doc))
    return doc, tree, origins


def _not_behaviour(doc: Document, parent: str) -> list[Problem]:
    """The problem of an ``extends`` that names a scenario or sweep file (which has no tree
    to start from), at the child's ``extends``."""
    data = load_yaml(parent).data
    if not isinstance(data, dict):
        return []
    kind = ("a sweep file (it has 'axes:')" if "axes" in data else
            "a scenario file (it has 'behaviour:')" if "behaviour" in data else None)
    return [] if kind is None else [doc.problem(
        "extends", f"'{doc.data['extends']}' is {kind}, not a behaviour file: extends names "
        "a behaviour file (the one a scenario's 'behaviour:' names)")]


def _inputs(path: str, message: str, data: Any) -> list[tuple[str, str]]:
    """(path, what) of the values besides ``path`` whose change can break the check that
    reported ``message`` at ``path`` in a merged behaviour document ``data``: a behaviour's
    joint groups (its own, or its coordinator's others' for a joint driven twice), the window a
    timing onset must lie in (its coordinator's start, the next one's or ``end``), the
    coordinator start before a start out of order, the last start before ``end``."""
    coords = data.get("coordinators") if isinstance(data, dict) else None
    coords = coords if isinstance(coords, dict) else {}
    names = list(coords)
    parts = path.split(".")

    def start(name: str) -> str:
        return f"coordinators.{name}.start"

    def groups(cname: str, bnames: list[str]) -> list[tuple[str, str]]:
        behaviours = coords.get(cname, {}).get("behaviours") if isinstance(
            coords.get(cname), dict) else None
        found = [behaviours[b].get("group") for b in bnames if isinstance(behaviours, dict)
                 and isinstance(behaviours.get(b), dict)]
        return [(f"joint_groups.{g}", "behaviour") for g in dict.fromkeys(found)
                if isinstance(g, str)]

    if parts == ["end"] and names:
        return [(start(names[-1]), "end")]
    if len(parts) == 3 and parts[0] == "coordinators" and parts[2] == "start" \
            and parts[1] in names and names.index(parts[1]) > 0:
        return [(start(names[names.index(parts[1]) - 1]), "start")]
    if len(parts) < 4 or parts[0] != "coordinators" or parts[2] != "behaviours":
        return []
    cname, bname = parts[1], parts[3]
    if "lies outside the window of coordinator" in message and cname in names:
        i = names.index(cname)
        after = start(names[i + 1]) if i + 1 < len(names) else "end"
        return [(start(cname), "behaviour"), (after, "behaviour")]
    if "would be driven by both" in message:
        behaviours = coords.get(cname, {}).get("behaviours") if isinstance(
            coords.get(cname), dict) else None
        return groups(cname, list(behaviours) if isinstance(behaviours, dict) else [])
    return groups(cname, [bname])


def _blame_child(problems: list[Problem], doc: Document, origins: dict[str, Origin],
                 child: str) -> list[Problem]:
    """A rule an inherited part of the tree keeps, broken by what the child file changed (a
    joint group it redefined, a coordinator start or ``end`` it moved): the problem at the
    child's value, where the change has to be made, saying what was inherited."""
    out = []
    for p in problems:
        if p.file != child:
            for path, what in _inputs(p.path, p.message, doc.data):
                origin = origins.get(path)
                if origin is None or origin.file != child:
                    continue
                place = Problem(origin.file, origin.line, origin.col, path, "") \
                    if path.startswith("joint_groups.") else doc.problem(path, "")
                message = f"{p.message} (the {what} inherited from {p.file}:{p.line})"
                if what == "end":  # the rule is the end's; the start is what moved
                    message = (f"the last coordinator must start before the end "
                               f"({doc.data['end']}, inherited from {p.file}:{p.line})")
                p = replace(place, message=message)
                break
        out.append(p)
    once = list(dict.fromkeys(out))
    return sorted(once, key=lambda p: (p.file != child, p.line, p.col))


def load_behaviour_with_origins(
    path: str | os.PathLike[str],
) -> tuple[BehaviourTree, dict[str, Origin]]:
    """A behaviour file (its ``extends`` resolved) and where each part of it was written.

    The origins map dotted paths (``name``, ``end``, ``joint_groups.<group>``,
    ``posture.<joint>``, ``coordinators.<c>``, ``coordinators.<c>.start``/``.release``,
    ``coordinators.<c>.behaviours.<b>``) to the file, line and column they came from, and the
    file whose value they replaced (see :mod:`brachi.config.extends`).
    """
    _, tree, origins = _resolve(os.fspath(path))
    return tree, origins


def load_behaviour(path: str | os.PathLike[str]) -> BehaviourTree:
    """A behaviour file (its ``extends`` resolved), validated and checked against the robot's
    joints and ranges."""
    return _resolve(os.fspath(path))[1]


def _missing(doc: Document, named: str) -> list[Problem]:
    """The problem of a scenario's `behaviour:` naming no file (relative to the scenario)."""
    behaviour = os.path.normpath(os.path.join(os.path.dirname(doc.file), named))
    why = not_a_file(behaviour)
    return [] if why is None else [doc.problem("behaviour", f"{why} '{behaviour}'"
                                               if why == "no such file" else
                                               f"'{behaviour}' is {why}")]


def load_scenario(
    path: str | os.PathLike[str], overrides: Sequence[str] = (), replaceable: int = 0,
    ladder: str | os.PathLike[str] | None = None,
) -> tuple[Scenario, BehaviourTree]:
    """A scenario file with ``--set`` overrides applied (the first ``replaceable`` of them
    may be given again, see `apply_overrides`), and the behaviour file it names (a path
    relative to the scenario file), both validated and cross-checked. A bare name that is
    no file ("overhand") is the shipped scenario of that name (`brachi.assets`). `ladder`: a
    ladder file whose ladder the scenario learns in place, every move
    (`brachi.config.ladder_file.on_ladder`; the overrides apply after it)."""
    doc = load_yaml(scenario_file(path))
    if ladder is not None:
        doc = on_ladder(doc, ladder)
    doc = apply_overrides(doc, overrides, replaceable=replaceable)
    try:
        scenario = validate_model(Scenario, doc)
    except ConfigError as err:  # a broken behaviour path is one more of the file's errors
        named = doc.data.get("behaviour") if isinstance(doc.data, dict) else None
        missing = _missing(doc, named) if isinstance(named, str) else []
        raise_problems(sorted([*err.problems, *missing],
                              key=lambda p: (p.file == SET, p.line, p.col)))
        raise
    behaviour = os.path.normpath(os.path.join(os.path.dirname(doc.file), scenario.behaviour))
    missing = _missing(doc, scenario.behaviour)
    problems: list[Problem] = list(missing)
    tree = None
    if not missing:
        try:
            tree_doc, tree, _ = _resolve(behaviour)
            problems.extend(check_runnable(tree, tree_doc))
        except ConfigError as exc:
            problems.extend(exc.problems)
    raise_problems([*check_scenario(scenario, doc, tree), *problems])
    assert tree is not None
    return scenario, tree
