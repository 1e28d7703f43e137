"""Validate brachi's YAML files and report every problem at its file, line and column.

Reading is :mod:`brachi.config.yamldoc` (the safe YAML dialect and its positions); a behaviour
file's ``extends`` is resolved by :mod:`brachi.config.extends`; here the data meets the
models, the robot (joints, ranges, markers) and the ``--set`` overrides.
"""

from __future__ import annotations

import copy
import difflib
import functools
import math
import os
import re
import types
import typing
from collections.abc import Iterable, Sequence
from dataclasses import replace
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from brachi.assets import joint_ranges, marker_names, scenario_file
from brachi.config.errors import ConfigError, Problem
from brachi.config.extends import Origin, merge, origins_of, parent_of
from brachi.config.models import BehaviourTree, LadderSpec, Scenario
from brachi.config.yamldoc import (
    MAX_ALIASES,
    MAX_BYTES,
    Document,
    Mark,
    hint,
    join_path,
    load_yaml,
    parse_yaml,
    raise_problems,
    shown,
)

__all__ = [
    "MAX_ALIASES",
    "MAX_BYTES",
    "Document",
    "Mark",
    "apply_overrides",
    "check_behaviour",
    "check_scenario",
    "check_runnable",
    "load_behaviour",
    "load_behaviour_with_origins",
    "load_scenario",
    "load_yaml",
    "parse_yaml",
    "regroup_overrides",
]

SET = "--set"  # the file name of problems in --set overrides

# --------------------------------------------------------------------------- validation

_SUBPATH = re.compile(r"([A-Za-z_$][\w $]*(?:\[\d+\]|\.[\w $]+)*): (.*)", re.S)
_MESSAGES = {
    "float_type": "must be a number",
    "float_parsing": "must be a number",
    "int_type": "must be a whole number",
    "int_parsing": "must be a whole number",
    "int_from_float": "must be a whole number",
    "string_type": "must be text",
    "bool_type": "must be true or false",
    "bool_parsing": "must be true or false",
    "dict_type": "must be a mapping",
    "model_type": "must be a mapping",
    "model_attributes_type": "must be a mapping",
    "list_type": "must be a list",
    "finite_number": "must be a finite number",
}


def error_message(err: dict[str, Any]) -> str:
    kind, value = err["type"], err.get("input")
    if kind == "missing":
        return "field required"
    if kind == "extra_forbidden":
        return f"unknown key '{err['loc'][-1]}'"
    if kind == "value_error":
        return err["msg"].removeprefix("Value error, ")
    if kind == "string_pattern_mismatch":
        return (f"{value!r} is not a valid name (letters, digits, '_' and spaces, "
                "not starting with a digit)")
    text = _MESSAGES.get(kind) or err["msg"].replace("Input should be", "must be", 1)
    if value is None or isinstance(value, str | int | float):
        text += f", got {shown(value)}"
    return text


def _keys_at(ann: Any, node: Any, parts: Sequence[str]) -> list[str]:
    """The keys of the model found by following ``parts`` from ``ann`` (data ``node``), or []
    where ``parts`` lead to anything but a model."""
    for part in parts:
        ann = _strip(ann)
        origin = typing.get_origin(ann)
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            fields = {f.alias or n: f for n, f in ann.model_fields.items()}
            if part not in fields:
                return []
            ann = fields[part].annotation
        elif origin is dict:
            ann = typing.get_args(ann)[1]
        elif origin is list:
            ann = typing.get_args(ann)[0]
        else:
            return []
        node = node.get(part) if isinstance(node, dict) else None
    ann = _strip(ann)
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [f.alias or n for n, f in ann.model_fields.items()]
    return []


def _problem(err: dict[str, Any], doc: Document, model: type[BaseModel]) -> Problem:
    """A pydantic error at the position of its ``loc`` in ``doc``."""
    kind, loc = err["type"], err["loc"]
    path = ""
    for seg in loc:
        if seg == "[key]":
            continue
        candidate = join_path(path, seg)
        if candidate in doc.values or kind == "missing":
            path = candidate  # other segments are union members ("constrained-str")
    message = error_message(err)
    match = _SUBPATH.fullmatch(message) if kind == "value_error" else None
    if match:
        sub = re.sub(r"\[(\d+)\]", r".\1", match[1])
        if join_path(path, sub) in doc.values or " " not in sub:
            path, message = join_path(path, sub), match[2]
    if kind == "extra_forbidden":
        *parents, name = path.split(".")
        keys = _keys_at(model, doc.data, parents)
        close = difflib.get_close_matches(name, keys, n=1) or [
            k for k in keys if k.startswith(name) or name.startswith(k)][:1]
        message += f" (did you mean '{close[0]}'?)" if close else ""
    return doc.problem(path, message, key=kind == "extra_forbidden" or loc[-1:] == ("[key]",))


M = typing.TypeVar("M", bound=BaseModel)


def validate_model(model: type[M], doc: Document) -> M:
    """``model`` from ``doc.data``; pydantic errors become a :class:`ConfigError`."""
    if not isinstance(doc.data, dict):  # the root: no path to name
        got = "it is empty" if doc.data is None else (
            "got a list" if isinstance(doc.data, list) else f"got {shown(doc.data)}")
        raise_problems([doc.problem(
            "", f"the file must be a mapping of keys such as 'name: ...', {got}")])
    try:
        return model.model_validate(doc.data)
    except ValidationError as exc:
        by_place: dict[tuple[str, int, int, str], list[str]] = {}
        for err in exc.errors(include_url=False):
            p = _problem(err, doc, model)
            by_place.setdefault((p.file, p.line, p.col, p.path), []).append(p.message)
        problems = [Problem(*place, _either(msgs)) for place, msgs in by_place.items()]
        raise ConfigError(sorted(problems, key=lambda p: (p.file == SET, p.line, p.col))) from None


def _either(messages: list[str]) -> str:
    """One message for the errors of each member of a union: "must be text or a list, got 5"."""
    messages = list(dict.fromkeys(messages))
    got = messages[0].rpartition(", got ")[2]
    tail = f", got {got}"
    if len(messages) > 1 and all(m.startswith("must be ") and m.endswith(tail) for m in messages):
        return "must be " + " or ".join(m[8 : -len(tail)] for m in messages) + tail
    return "; ".join(messages)


# --------------------------------------------------------------------------- robot checks


def _outside(angle: float, joint: str, lo: float, hi: float) -> str:
    return f"angle {angle:g} rad is outside the range of joint '{joint}' [{lo:g}, {hi:g}] rad"


def check_behaviour(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """Joints named in ``joint_groups`` and ``posture`` exist on the robot, and every knot
    angle and posture angle (rad) lies inside the range of each joint it drives."""
    ranges = joint_ranges()
    known = list(ranges)
    problems = []
    for joint, angle in tree.posture.items():
        path = f"posture.{joint}"
        if joint not in ranges:
            problems.append(doc.problem(path, f"unknown joint '{joint}'" + hint(joint, known),
                                        key=True))
        elif not ranges[joint][0] <= angle <= ranges[joint][1]:
            problems.append(doc.problem(path, _outside(angle, joint, *ranges[joint])))
    for group, channels in tree.joint_groups.items():
        for channel, joints in channels.items():
            for i, joint in enumerate(joints):
                if joint not in ranges:
                    problems.append(doc.problem(f"joint_groups.{group}.{channel}.{i}",
                                                f"unknown joint '{joint}'" + hint(joint, known)))
    problems.extend(_onsets_outside(tree, doc))
    for cname, coord in tree.coordinators.items():
        drivers: dict[str, str] = {}  # joint -> "behaviour.channel" driving it in this window
        for bname, beh in coord.behaviours.items():
            channels = tree.joint_groups[beh.group]
            for channel, joints in channels.items():
                for joint in joints:
                    here = f"{bname}.{channel}"
                    if joint in drivers:
                        problems.append(doc.problem(
                            f"coordinators.{cname}.behaviours.{bname}.group",
                            f"joint '{joint}' would be driven by both {drivers[joint]} and "
                            f"{here} in coordinator '{cname}'"))
                    drivers.setdefault(joint, here)
            for i, knot in enumerate(beh.knots):
                for channel, angle in knot.angles.items():
                    for joint in channels.get(channel, []):
                        lo, hi = ranges.get(joint, (-math.inf, math.inf))
                        if not lo <= angle <= hi:
                            path = f"coordinators.{cname}.behaviours.{bname}.knots.{i}.{channel}"
                            problems.append(doc.problem(path, _outside(angle, joint, lo, hi)))
                            break
    return problems


def _onsets_outside(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """Each timing coefficient's onset lies inside its coordinator's window (Eq. 2 would
    otherwise clamp it silently, and the file would not say what runs)."""
    from brachi.control.trajectory import ONSET_MARGIN

    problems = []
    for cname, (t0, t1) in tree.windows().items():
        margin = ONSET_MARGIN * (t1 - t0)
        lo, hi = margin, t1 - t0 - margin
        for bname, beh in tree.coordinators[cname].behaviours.items():
            onset = beh.onset_time
            if beh.timing is None or lo <= onset <= hi:
                continue
            path = f"coordinators.{cname}.behaviours.{bname}"
            what = "onset" if beh.onset is not None else "the default onset (the knots' middle)"
            problems.append(doc.problem(f"{path}.{'onset' if beh.onset is not None else 'timing'}",
                                        f"{what} {onset:g} s lies outside the window of "
                                        f"coordinator '{cname}' ({lo:.3g} to {hi:.3g} s from "
                                        "its start): "
                                        "Eq. 2 would clamp it; set `onset:` inside"))
    return problems


def check_runnable(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """What a trial needs beyond a valid tree: exactly one coordinator releases the free hand
    (the locomotion that a catch ends)."""
    releasing = [c for c, coord in tree.coordinators.items() if coord.release == "free hand"]
    if not releasing:
        # point at the last release written (perhaps a file extending another), else the list
        written = [f"coordinators.{c}.release" for c in tree.coordinators
                   if f"coordinators.{c}.release" in doc.values]
        where = written[-1] if written else "coordinators"
        return [doc.problem(where, "no coordinator says 'release: free hand': a trial needs "
                            "one (the locomotion that reaches for the target bar)",
                            key=not written)]
    return [doc.problem(f"coordinators.{c}.release", f"only one coordinator may release the "
                        f"free hand ('{releasing[0]}' already does)") for c in releasing[1:]]


def _check_marker(doc: Document, path: str, marker: str, followed: Sequence[str],
                  markers: Sequence[str], points: Sequence[str] = ()) -> Problem | None:
    if marker in points:
        return None
    if marker not in markers:
        extra = ": use a robot marker, 'cog' or 'com'" if points else ""
        return doc.problem(path, f"unknown marker '{marker}'" + hint(marker, markers) + extra)
    if marker not in followed:
        return doc.problem(path, f"marker '{marker}' is not followed by the tracker: add it "
                           "to tracker.markers")
    return None


def timing_names(tree: BehaviourTree) -> set[str]:
    """The coefficients that move a motion in time (Eq. 2): each must stay above 0."""
    return {b.timing for c in tree.coordinators.values() for b in c.behaviours.values()
            if b.timing}


@functools.cache
def _cog_markers(free_hand: str) -> tuple[str, ...]:
    """The markers the tracker's centre-of-gravity model reads (`brachi.sim.cog_model`)."""
    import mujoco

    from brachi.assets import ROBOT_XML
    from brachi.sim.cog_model import cog_model

    return cog_model(mujoco.MjModel.from_xml_path(str(ROBOT_XML)), free_hand).markers


def check_scenario(
    scenario: Scenario, doc: Document, tree: BehaviourTree | None = None
) -> list[Problem]:
    """Markers exist on the robot, are listed once, and every index reads a marker the tracker
    follows (or ``cog``/``com`` for a single ``of``); given the behaviour tree, every
    coefficient named is named by some behaviour and timing coefficients stay above 0."""
    markers = marker_names()
    followed = scenario.tracker.markers
    problems = []
    for i, marker in enumerate(followed):
        if marker not in markers:
            problems.append(doc.problem(f"tracker.markers.{i}", f"unknown marker '{marker}'"
                                        + hint(marker, markers)))
        elif marker in followed[:i]:
            problems.append(doc.problem(f"tracker.markers.{i}",
                                        f"marker '{marker}' is listed twice"))
    later = scenario.continuous.indices
    for name, spec in later.items():
        if spec == "same" and name not in scenario.indices:
            problems.append(doc.problem(f"continuous.indices.{name}", f"`same`: no index "
                                        f"'{name}' in `indices`" + hint(name,
                                                                         list(scenario.indices))))
    for path_of, index in [*((f"indices.{n}.of", s) for n, s in scenario.indices.items()),
                           *((f"continuous.indices.{n}.of", s) for n, s in later.items()
                             if s != "same")]:
        path = path_of
        if index.of == "cog":
            needed = [m for m in _cog_markers(scenario.robot.free_hand) if m not in followed]
            found = [doc.problem(path, f"the tracker estimates 'cog' from the markers "
                                 f"{', '.join(_cog_markers(scenario.robot.free_hand))}: add "
                                 f"{', '.join(needed)} to tracker.markers")] if needed else []
        elif isinstance(index.of, str):
            found = [_check_marker(doc, path, index.of, followed, markers, ("cog", "com"))]
        else:
            found = [_check_marker(doc, f"{path}.{j}", m, followed, markers)
                     for j, m in enumerate(index.of)]
        problems.extend(p for p in found if p is not None)
    if tree is None:
        return problems
    from brachi.control.trajectory import timing_range

    timing = timing_names(tree)
    for name, value in scenario.coefficients.items():
        if name not in timing:
            continue
        low, high = timing_range(tree, name)  # past it Eq. 2 holds the onset at the margin
        if value <= 0:
            problems.append(doc.problem(f"coefficients.{name}", f"timing coefficient "
                                        f"'{name}' must be above 0 (Eq. 2), got {value:g}"))
        elif not low <= value <= high:
            problems.append(doc.problem(
                f"coefficients.{name}", f"timing coefficient '{name}' {value:g} would move its "
                f"onset past its window's margin, where Eq. 2 holds it: give a value in "
                f"[{low:.4g}, {high:.4g}]"))
    low = scenario.learning.bounds[0]
    learned_timing = [n for n in scenario.learning.coefficients if n in timing]
    if learned_timing and low <= 0:
        problems.append(doc.problem("learning.bounds.0", f"must be above 0: the timing "
                                    f"coefficient '{learned_timing[0]}' is learned (Eq. 2 needs "
                                    f"t > 0), got {low:g}"))
    known = tree.coefficient_names()
    for section in ("learning", "continuous"):
        seen: set[str] = set()
        for i, name in enumerate(getattr(scenario, section).coefficients):
            path = f"{section}.coefficients.{i}"
            if name not in known:
                problems.append(doc.problem(path, f"no behaviour names coefficient '{name}'"
                                            + hint(name, known)))
            elif name in seen:
                problems.append(doc.problem(path, f"coefficient '{name}' is listed twice"))
            seen.add(name)
    ladder, moves = scenario.ladder, scenario.continuous.moves
    if moves > 1 and ladder.start + moves > ladder.count - 1:
        problems.append(doc.problem("continuous.moves", f"{moves} moves from bar {ladder.start} "
                                    f"need {ladder.start + moves + 1} bars; the ladder has "
                                    f"{ladder.count}"))
    if moves > 1 and ladder.target != ladder.start + 1:
        problems.append(doc.problem("ladder.target", f"moves learned one after another start "
                                    f"with the move to the next bar, {ladder.start + 1}; got "
                                    f"{ladder.target}"))
    for name in scenario.coefficients:
        if name not in known:
            problems.append(doc.problem(f"coefficients.{name}", f"no behaviour names coefficient "
                                        f"'{name}'" + hint(name, known), key=True))
    low, high = scenario.learning.bounds
    for name in dict.fromkeys(scenario.learning.coefficients):
        value = scenario.coefficients.get(name, 1.0)
        if name in known and not low <= value <= high:
            # a learner would start from the bound instead, or a step's rail would move it
            given = f"coefficients.{name}" in doc.values
            what = f"{value:g}" if given else f"{value:g} (no initial value: 1)"
            problems.append(doc.problem(f"coefficients.{name}" if given else "learning.bounds",
                                        f"the learned coefficient '{name}' starts at {what}, "
                                        f"outside learning.bounds [{low:g}, {high:g}]"))
    return problems


# --------------------------------------------------------------------------- --set overrides


def _strip(ann: Any) -> Any:
    """``ann`` without ``Annotated`` metadata and without ``None`` in a union."""
    if typing.get_origin(ann) is typing.Annotated:
        return _strip(typing.get_args(ann)[0])
    if typing.get_origin(ann) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(ann) if a is not type(None)]
        return _strip(args[0]) if len(args) == 1 else typing.Union[tuple(args)]  # noqa: UP007
    return ann


def _no_key(part: str, prefix: Sequence[str], options: Iterable[str]) -> str:
    where = f"'{'.'.join(prefix)}'" if prefix else "the file"
    return f"no such key '{part}' in {where}" + hint(part, list(options))


def _find_field(ann: Any, node: Any, parts: Sequence[str], at: int = 0) -> tuple[int, str] | None:
    """None if ``parts[at:]`` names a field of type ``ann`` (data ``node``), else the index of
    the first part that does not and why."""
    for i in range(at, len(parts)):
        part, prefix, ann = parts[i], parts[:i], _strip(ann)
        origin = typing.get_origin(ann)
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            fields = {f.alias or n: f for n, f in ann.model_fields.items()}
            if part not in fields:
                return i, _no_key(part, prefix, fields)
            ann, node = fields[part].annotation, node.get(part) if isinstance(node, dict) else None
        elif origin is dict:
            if not isinstance(node, dict) or part not in node:
                return i, _no_key(part, prefix, node if isinstance(node, dict) else [])
            ann, node = typing.get_args(ann)[1], node[part]
        elif origin in (list, tuple):
            name = ".".join(prefix)
            if not isinstance(node, list):  # the model's default, which an item cannot change
                return i, (f"no item {part} in '{name}': the file does not give '{name}' (its "
                           "default is used); give the whole list in the file")
            if not (part.isdigit() and int(part) < len(node)):
                return i, f"no item {part} in '{name}' ({len(node)} items)"
            args = [a for a in typing.get_args(ann) if a is not Ellipsis]
            ann, node = args[min(int(part), len(args) - 1)], node[int(part)]
        elif origin in (typing.Union, types.UnionType):
            misses = [_find_field(a, node, parts, i) for a in typing.get_args(ann)]
            return None if None in misses else misses[0]
        else:
            return i, f"no such key '{part}': '{'.'.join(prefix)}' is a single value"
    return None


def _put(data: Any, parts: Sequence[str], value: Any) -> None:
    """Set ``data[parts[0]][parts[1]]... = value``, making missing mappings on the way."""
    for part in parts[:-1]:
        if isinstance(data, dict):
            data = data.setdefault(part, {})
        elif isinstance(data, list):
            data = data[int(part)]
        else:
            return  # the file's own value is wrong; validation reports it
    if isinstance(data, dict):
        data[parts[-1]] = value
    elif isinstance(data, list):
        data[int(parts[-1])] = value


def apply_overrides(
    doc: Document, overrides: Sequence[str], model: type[BaseModel] = Scenario,
    replaceable: int = 0,
) -> Document:
    """``doc`` with each ``KEY=VALUE`` override applied, positions ``--set:N:col``.

    KEY is a dotted path naming a field of ``model`` (present in the file or defaulted) or an
    existing dict key or list index; VALUE is one YAML scalar, read with the file's rules. A
    KEY given twice is an error (one of the two would be ignored), except that the first
    ``replaceable`` overrides (a run's own, say) may be replaced by later ones.
    """
    if not overrides:
        return doc
    out = Document(doc.file, copy.deepcopy(doc.data), dict(doc.values), dict(doc.keys))
    problems = []
    given: dict[tuple[str, ...], str] = {}
    for n, text in enumerate(overrides, start=1):
        key, eq, raw = text.partition("=")
        if not eq:
            problems.append(Problem(SET, n, 1, "", f"expected KEY=VALUE, got {text!r}"))
            continue
        parts = key.split(".")
        if n > replaceable:
            twice = next((t for k, t in given.items() if k[:len(parts)] == tuple(parts)
                          or tuple(parts[:len(k)]) == k), None)
            if twice is not None:
                problems.append(Problem(SET, n, 1, key, f"also given as --set {twice!r}: one of "
                                        "the two would be ignored; give it once"))
                continue
            given[tuple(parts)] = text
        miss = _find_field(model, out.data, parts)
        if miss:
            col = 1 + sum(len(p) + 1 for p in parts[: miss[0]])
            problems.append(Problem(SET, n, col, key, miss[1]))
            continue
        try:
            value = parse_yaml(raw, SET, line=n, col=len(key) + 2).data
        except ConfigError as exc:
            problems.extend(replace(p, path=p.path or key) for p in exc.problems)
            continue
        if isinstance(value, dict | list):
            problems.append(Problem(SET, n, len(key) + 2, key, "VALUE must be a single value "
                                    "(a number, text, true/false or null)"))
            continue
        _put(out.data, parts, value)
        for i in range(1, len(parts)):  # mappings the override creates
            col = 1 + sum(len(p) + 1 for p in parts[: i - 1])
            out.values.setdefault(".".join(parts[:i]), Mark(SET, n, col))
        out.values[key], out.keys[key] = Mark(SET, n, len(key) + 2), Mark(SET, n, 1)
    raise_problems(problems)
    return out


def regroup_overrides(err: ConfigError, groups: Sequence[tuple[str, int, bool]]) -> ConfigError:
    """``err`` with each ``--set:N`` problem put where its override was given: ``groups`` are
    (where, how many, as_option) in the order the overrides were applied; ``--set`` groups
    are numbered from 1 again, an option's (``--seed``) column counts from its value, any
    other source (a run's config.json) is blamed at its line 1."""
    problems = []
    for p in err.problems:
        line = p.line
        for where, count, as_option in groups:
            if p.file != SET or line > count:
                line -= count
                continue
            if where == SET:
                p = replace(p, line=line)
            elif as_option:
                p = replace(p, file=where, line=1, col=max(1, p.col - len(p.path) - 1))
            else:
                p = replace(p, file=where, line=1, col=1,
                            message=f"override {line}: {p.message}")
            break
        problems.append(p)
    return ConfigError(problems)


# --------------------------------------------------------------------------- loading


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
    return [] if os.path.isfile(behaviour) else [
        doc.problem("behaviour", f"no such file '{behaviour}'")]


def load_scenario(
    path: str | os.PathLike[str], overrides: Sequence[str] = (), replaceable: int = 0,
) -> tuple[Scenario, BehaviourTree]:
    """A scenario file with ``--set`` overrides applied (the first ``replaceable`` of them
    may be given again, see `apply_overrides`), and the behaviour file it names (a path
    relative to the scenario file), both validated and cross-checked. A bare name that is
    no file ("overhand") is the shipped scenario of that name (`brachi.assets`)."""
    doc = apply_overrides(load_yaml(scenario_file(path)), overrides, replaceable=replaceable)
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


class _LadderFile(BaseModel):
    """A file read for its `ladder:` alone (a scenario file, or one with only that key)."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    ladder: LadderSpec


def load_ladder(path: str | os.PathLike[str]) -> LadderSpec:
    """The `ladder:` of a YAML file (a scenario file's, or a file with that key alone),
    validated as a scenario's; ConfigError at its file:line:col otherwise."""
    return validate_model(_LadderFile, load_yaml(path)).ladder
