"""Load brachi's YAML files safely, and report every problem at its file, line and column.

The YAML dialect is PyYAML's safe subset with YAML 1.2 scalars: ``true``/``false`` are the
only booleans (an unquoted ``yes``, ``no``, ``on``, ``off``, ``y`` or ``n`` is an error),
``1e3`` and ``.5e2`` are floats, ``010`` is ten, dates stay text, and non-finite numbers,
duplicate keys, more than ``MAX_ALIASES`` aliases and files over ``MAX_BYTES`` are errors.
"""

from __future__ import annotations

import copy
import difflib
import math
import os
import re
import types
import typing
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar, NamedTuple

import yaml
from pydantic import BaseModel, ValidationError

from brachi.assets import joint_ranges, marker_names
from brachi.config.errors import ConfigError, Problem
from brachi.config.models import BehaviourTree, Scenario

__all__ = [
    "Document",
    "Mark",
    "apply_overrides",
    "check_behaviour",
    "check_scenario",
    "load_behaviour",
    "load_scenario",
    "load_yaml",
    "parse_yaml",
]

MAX_BYTES = 1_000_000  # a document over 1 MB is refused
MAX_ALIASES = 100  # more aliases than this is refused
MAX_EXPANDED = 100_000  # values reached a second time through aliases
SET = "--set"  # the file name of problems in --set overrides

# --------------------------------------------------------------------------- positions


class Mark(NamedTuple):
    """A 1-based position; ``file`` is ``--set`` and ``line`` the override's number for
    positions inside ``--set`` overrides."""

    file: str
    line: int
    col: int


@dataclass
class Document:
    """Plain data of one YAML document and where each value came from.

    ``values`` maps a dotted path (``""`` for the root, list indices as numbers) to the
    position of its value node; ``keys`` maps the path of each mapping entry to its key node.
    """

    file: str
    data: Any
    values: dict[str, Mark] = field(default_factory=dict)
    keys: dict[str, Mark] = field(default_factory=dict)

    def where(self, path: str, *, key: bool = False) -> Mark:
        """Position of ``path`` (its key if ``key``), else of its nearest recorded ancestor."""
        if key and path in self.keys:
            return self.keys[path]
        while path not in self.values and path:
            path = path.rpartition(".")[0]
        return self.values.get(path, Mark(self.file, 1, 1))

    def problem(self, path: str, message: str, *, key: bool = False) -> Problem:
        return Problem(*self.where(path, key=key), path, message)


def _join(path: str, key: object) -> str:
    return f"{path}.{key}" if path else str(key)


def _raise(problems: Iterable[Problem]) -> None:
    problems = list(problems)
    if problems:
        raise ConfigError(problems)


def _hint(name: str, options: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, options, n=1)
    if close:
        return f" (did you mean '{close[0]}'?)"
    if len(options) <= 8:
        return f" (known: {', '.join(options) or 'none'})"
    return ""


def _show(value: object) -> str:
    """A scalar as it would be written in YAML."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


# --------------------------------------------------------------------------- safe YAML

_T = "tag:yaml.org,2002:"
NULL, BOOL, INT, FLOAT, STR, SEQ, MAP, MERGE = (
    _T + s for s in ("null", "bool", "int", "float", "str", "seq", "map", "merge")
)
YAML11_BOOL = "tag:brachi:yaml11-bool"


class SafeLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` with YAML 1.2 core scalars, a YAML 1.1 boolean trap and an alias
    limit. Use it to compose nodes; :func:`parse_yaml` builds the data."""

    yaml_implicit_resolvers: ClassVar[dict] = {}

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.aliases = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            self.aliases += 1
            if self.aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise yaml.composer.ComposerError(
                    None, None, f"more than {MAX_ALIASES} aliases", mark
                )
        return super().compose_node(parent, index)


for _tag, _pattern, _first in (
    (BOOL, r"true|True|TRUE|false|False|FALSE", "tTfF"),
    (YAML11_BOOL, r"(?i:yes|no|on|off)", "yYnNoO"),
    (NULL, r"~|null|Null|NULL|", ["~", "n", "N", ""]),
    (INT, r"[-+]?[0-9]+", "-+0123456789"),
    (
        FLOAT,
        r"[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+(?=[eE]))(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
        "-+0123456789.",
    ),
    (MERGE, r"<<", "<"),
):
    SafeLoader.add_implicit_resolver(_tag, re.compile(rf"^(?:{_pattern})$"), list(_first))

_BAD = object()  # a scalar that could not be built; a problem has been recorded


class _Builder:
    """Builds plain data from composed nodes, recording positions and problems."""

    def __init__(self, doc: Document, line: int, col: int) -> None:
        self.doc, self.line, self.col = doc, line, col
        self.problems: list[Problem] = []
        self.seen: set[int] = set()
        self.open: set[int] = set()
        self.expanded = 0

    def mark(self, mark: yaml.Mark) -> Mark:
        return _mark(self.doc.file, mark, self.line, self.col)

    def fail(self, mark: yaml.Mark, path: str, message: str) -> None:
        self.problems.append(Problem(*self.mark(mark), path, message))

    def build(self, node: yaml.Node, path: str) -> Any:
        if id(node) in self.open:
            self.fail(node.start_mark, path, "recursive alias")
            return _BAD
        if id(node) in self.seen:
            self.expanded += 1
            if self.expanded > MAX_EXPANDED:
                self.fail(node.start_mark, path, f"aliases expand to over {MAX_EXPANDED} values")
                raise ConfigError(self.problems)
        self.seen.add(id(node))
        self.doc.values[path] = self.mark(node.start_mark)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        self.open.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode) and node.tag == SEQ:
                return [self.build(child, _join(path, i)) for i, child in enumerate(node.value)]
            if isinstance(node, yaml.MappingNode) and node.tag == MAP:
                return self.mapping(node, path)
            self.fail(node.start_mark, path, f"unsupported tag '{node.tag.replace(_T, '!!')}'")
            return _BAD
        finally:
            self.open.discard(id(node))

    def scalar(self, node: yaml.ScalarNode, path: str) -> Any:
        tag, text = node.tag, node.value
        try:
            if tag == STR:
                return text
            if tag == NULL:
                return None
            if tag == BOOL and text.lower() in ("true", "false"):
                return text.lower() == "true"
            if tag == INT:
                return int(text)
            if tag == FLOAT:
                value = float(text.lower().replace(".inf", "inf").replace(".nan", "nan"))
                if math.isfinite(value):
                    return value
                self.fail(node.start_mark, path, f"non-finite number '{text}' is not allowed")
                return _BAD
        except ValueError:
            pass
        if tag == YAML11_BOOL:
            message = (
                f"'{text}' is a YAML 1.1 boolean: write true or false, "
                f"or quote it (\"{text}\") if you mean text"
            )
        elif tag in (BOOL, INT, FLOAT):
            message = f"'{text}' is not a valid {tag.removeprefix(_T)}"
        else:
            message = f"unsupported tag '{tag.replace(_T, '!!')}'"
        self.fail(node.start_mark, path, message)
        return _BAD

    def key(self, node: yaml.Node, path: str) -> str | None:
        if not isinstance(node, yaml.ScalarNode):
            self.fail(node.start_mark, path, "a key must be text, not a list or mapping")
            return None
        key = self.scalar(node, _join(path, node.value))
        if key is _BAD:
            return None
        if not isinstance(key, str):
            self.fail(node.start_mark, _join(path, node.value), f"key {node.value} must be "
                      f"text: quote it (\"{node.value}\")")
            return None
        return key

    def mapping(self, node: yaml.MappingNode, path: str) -> dict[str, Any]:
        out: dict[str, Any] = {}
        first: dict[str, int] = {}
        merges = []
        for key_node, value_node in node.value:
            if key_node.tag == MERGE:
                merges.append(value_node)
                continue
            key = self.key(key_node, path)
            if key is None:
                continue
            key_path = _join(path, key)
            if key in first:
                self.fail(key_node.start_mark, key_path,
                          f"duplicate key '{key}' (first at line {first[key]})")
                continue
            first[key] = self.mark(key_node.start_mark).line
            self.doc.keys[key_path] = self.mark(key_node.start_mark)
            out[key] = self.build(value_node, key_path)
        for source in merges:
            self.merge(out, source, path)
        return out

    def merge(self, out: dict[str, Any], source: yaml.Node, path: str) -> None:
        """Add the entries of a ``<<`` merge that ``out`` does not give itself."""
        sources = source.value if isinstance(source, yaml.SequenceNode) else [source]
        for src in sources:
            if not isinstance(src, yaml.MappingNode):
                self.fail(src.start_mark, path, "'<<' merges a mapping or a list of mappings")
                continue
            saved = self.doc.values, self.doc.keys
            self.doc.values, self.doc.keys = {}, {}
            try:
                merged = self.build(src, path)
            finally:
                (values, keys), (self.doc.values, self.doc.keys) = (
                    (self.doc.values, self.doc.keys), saved)
            for key, value in merged.items() if isinstance(merged, dict) else ():
                if key in out:
                    continue
                out[key] = value
                key_path = _join(path, key)
                for mine, theirs in ((self.doc.values, values), (self.doc.keys, keys)):
                    mine.update((p, m) for p, m in theirs.items()
                                if p == key_path or p.startswith(key_path + "."))


def _mark(file: str, mark: yaml.Mark, line: int, col: int) -> Mark:
    """PyYAML's 0-based mark, offset so that the text starts at (line, col), 1-based."""
    return Mark(file, line + mark.line, (col if mark.line == 0 else 1) + mark.column)


def parse_yaml(text: str, file: str = "<string>", *, line: int = 1, col: int = 1) -> Document:
    """Parse one YAML document from ``text``; positions are offset so the text starts at
    ``line``, ``col``. Raises :class:`ConfigError` for any problem."""
    if len(text) > MAX_BYTES or len(text.encode()) > MAX_BYTES:
        raise ConfigError([Problem(file, line, col, "", "document is over 1 MB")])
    doc = Document(file, None, {"": Mark(file, line, col)})
    loader = None
    try:
        loader = SafeLoader(text)
        node = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        message = exc.problem or exc.context or "invalid YAML"
        if exc.context and exc.problem and exc.problem.startswith("but "):
            message = f"{exc.context}, {exc.problem}"
        elif exc.context and exc.context_mark and exc.problem:
            message += f" ({exc.context} at line {_mark(file, exc.context_mark, line, col).line})"
        raise ConfigError([Problem(*_mark(file, mark, line, col), "", message)]) from None
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        start = col if "\n" not in before else 1
        where = Mark(file, line + before.count("\n"), start + len(before.rpartition("\n")[2]))
        char = exc.character if isinstance(exc.character, int) else ord(exc.character)
        message = f"character #x{char:02x} is not allowed in YAML"
        raise ConfigError([Problem(*where, "", message)]) from None
    finally:
        if loader is not None:
            loader.dispose()
    if node is not None:
        builder = _Builder(doc, line, col)
        doc.data = builder.build(node, "")
        once = {(p.line, p.col, p.message): p for p in reversed(builder.problems)}
        _raise(sorted(once.values(), key=lambda p: (p.line, p.col)))
    return doc


def load_yaml(path: str | os.PathLike[str]) -> Document:
    """Read and parse one YAML file (UTF-8, at most 1 MB)."""
    file = os.fspath(path)
    try:
        raw = Path(file).read_bytes()
    except OSError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"cannot read file: {exc.strerror}")]) from None
    if len(raw) > MAX_BYTES:
        raise ConfigError([Problem(file, 1, 1, "", f"file is over 1 MB ({len(raw)} bytes)")])
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - raw.rfind(b"\n", 0, exc.start)
        raise ConfigError([Problem(file, line, col, "", "file is not UTF-8 text")]) from None
    return parse_yaml(text, file)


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


def _message(err: dict[str, Any]) -> str:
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
        text += f", got {_show(value)}"
    return text


def _problem(err: dict[str, Any], doc: Document) -> Problem:
    """A pydantic error at the position of its ``loc`` in ``doc``."""
    kind, loc = err["type"], err["loc"]
    path = ""
    for seg in loc:
        if seg == "[key]":
            continue
        candidate = _join(path, seg)
        if candidate in doc.values or kind == "missing":
            path = candidate  # other segments are union members ("constrained-str")
    message = _message(err)
    match = _SUBPATH.fullmatch(message) if kind == "value_error" else None
    if match:
        sub = re.sub(r"\[(\d+)\]", r".\1", match[1])
        if _join(path, sub) in doc.values or " " not in sub:
            path, message = _join(path, sub), match[2]
    return doc.problem(path, message, key=kind == "extra_forbidden" or loc[-1:] == ("[key]",))


M = typing.TypeVar("M", bound=BaseModel)


def _validate(model: type[M], doc: Document) -> M:
    """``model`` from ``doc.data``; pydantic errors become a :class:`ConfigError`."""
    try:
        return model.model_validate(doc.data)
    except ValidationError as exc:
        by_place: dict[tuple[str, int, int, str], list[str]] = {}
        for err in exc.errors(include_url=False):
            p = _problem(err, doc)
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
            problems.append(doc.problem(path, f"unknown joint '{joint}'" + _hint(joint, known),
                                        key=True))
        elif not ranges[joint][0] <= angle <= ranges[joint][1]:
            problems.append(doc.problem(path, _outside(angle, joint, *ranges[joint])))
    for group, channels in tree.joint_groups.items():
        for channel, joints in channels.items():
            for i, joint in enumerate(joints):
                if joint not in ranges:
                    problems.append(doc.problem(f"joint_groups.{group}.{channel}.{i}",
                                                f"unknown joint '{joint}'" + _hint(joint, known)))
    for cname, coord in tree.coordinators.items():
        for bname, beh in coord.behaviours.items():
            channels = tree.joint_groups[beh.group]
            for i, knot in enumerate(beh.knots):
                for channel, angle in knot.angles.items():
                    for joint in channels.get(channel, []):
                        lo, hi = ranges.get(joint, (-math.inf, math.inf))
                        if not lo <= angle <= hi:
                            path = f"coordinators.{cname}.behaviours.{bname}.knots.{i}.{channel}"
                            problems.append(doc.problem(path, _outside(angle, joint, lo, hi)))
                            break
    return problems


def check_scenario(
    scenario: Scenario, doc: Document, tree: BehaviourTree | None = None
) -> list[Problem]:
    """Markers exist on the robot (or are ``cog``/``com`` for a single index ``of``), and,
    given the behaviour tree, every coefficient named is named by some behaviour."""
    markers = marker_names()
    problems = []
    for i, marker in enumerate(scenario.tracker.markers):
        if marker not in markers:
            problems.append(doc.problem(f"tracker.markers.{i}", f"unknown marker '{marker}'"
                                        + _hint(marker, markers)))
    for name, index in scenario.indices.items():
        path = f"indices.{name}.of"
        if isinstance(index.of, str):
            if index.of not in (*markers, "cog", "com"):
                problems.append(doc.problem(path, f"unknown marker '{index.of}'"
                                            + _hint(index.of, markers)
                                            + ": use a robot marker, 'cog' or 'com'"))
            continue
        for j, marker in enumerate(index.of):
            if marker not in markers:
                problems.append(doc.problem(f"{path}.{j}", f"unknown marker '{marker}'"
                                            + _hint(marker, markers)))
    if tree is None:
        return problems
    known = tree.coefficient_names()
    seen: set[str] = set()
    for i, name in enumerate(scenario.learning.coefficients):
        path = f"learning.coefficients.{i}"
        if name not in known:
            problems.append(doc.problem(path, f"no behaviour names coefficient '{name}'"
                                        + _hint(name, known)))
        elif name in seen:
            problems.append(doc.problem(path, f"coefficient '{name}' is listed twice"))
        seen.add(name)
    for name in scenario.coefficients:
        if name not in known:
            problems.append(doc.problem(f"coefficients.{name}", f"no behaviour names coefficient "
                                        f"'{name}'" + _hint(name, known), key=True))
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
    return f"no such key '{part}' in {where}" + _hint(part, list(options))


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
        elif origin is list:
            size = len(node) if isinstance(node, list) else 0
            if not (part.isdigit() and int(part) < size):
                return i, f"no item {part} in '{'.'.join(prefix)}' ({size} items)"
            ann, node = typing.get_args(ann)[0], node[int(part)]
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
    doc: Document, overrides: Sequence[str], model: type[BaseModel] = Scenario
) -> Document:
    """``doc`` with each ``KEY=VALUE`` override applied, positions ``--set:N:col``.

    KEY is a dotted path naming a field of ``model`` (present in the file or defaulted) or an
    existing dict key or list index; VALUE is one YAML scalar, read with the file's rules.
    """
    if not overrides:
        return doc
    out = Document(doc.file, copy.deepcopy(doc.data), dict(doc.values), dict(doc.keys))
    problems = []
    for n, text in enumerate(overrides, start=1):
        key, eq, raw = text.partition("=")
        if not eq:
            problems.append(Problem(SET, n, 1, "", f"expected KEY=VALUE, got {text!r}"))
            continue
        parts = key.split(".")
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
    _raise(problems)
    return out


# --------------------------------------------------------------------------- loading


def load_behaviour(path: str | os.PathLike[str]) -> BehaviourTree:
    """A behaviour file, validated and checked against the robot's joints and ranges."""
    doc = load_yaml(path)
    tree = _validate(BehaviourTree, doc)
    _raise(check_behaviour(tree, doc))
    return tree


def load_scenario(
    path: str | os.PathLike[str], overrides: Sequence[str] = ()
) -> tuple[Scenario, BehaviourTree]:
    """A scenario file with ``--set`` overrides applied, and the behaviour file it names
    (a path relative to the scenario file), both validated and cross-checked."""
    doc = apply_overrides(load_yaml(path), overrides)
    scenario = _validate(Scenario, doc)
    behaviour = os.path.normpath(os.path.join(os.path.dirname(doc.file), scenario.behaviour))
    problems: list[Problem] = []
    tree = None
    if not os.path.isfile(behaviour):
        problems.append(doc.problem("behaviour", f"no such file '{behaviour}'"))
    else:
        try:
            tree = load_behaviour(behaviour)
        except ConfigError as exc:
            problems.extend(exc.problems)
    _raise([*check_scenario(scenario, doc, tree), *problems])
    assert tree is not None
    return scenario, tree
