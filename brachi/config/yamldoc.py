"""brachi's YAML dialect, read safely, with the file, line and column of every value.

The dialect is PyYAML's safe subset with YAML 1.2 scalars: ``true``/``false`` are the only
booleans (an unquoted ``yes``, ``no``, ``on`` or ``off`` is an error; ``y`` and ``n`` are
text), ``1e3`` and ``.5e2`` are floats, ``010`` is ten, dates stay text, and non-finite
numbers, integers beyond ``MAX_INT``, duplicate keys, tags other than the core ones, more than
``MAX_ALIASES`` aliases, nesting deeper than ``MAX_DEPTH`` and files over ``MAX_BYTES`` are
errors. Nothing in a file is evaluated.
"""

from __future__ import annotations

import difflib
import errno
import math
import os
import re
import stat
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, NamedTuple

import yaml

from brachi.config.errors import ConfigError, Problem

__all__ = ["MAX_ALIASES", "MAX_BYTES", "MAX_DEPTH", "MAX_INT", "Document", "Mark", "load_yaml",
           "parse_yaml", "read_bounded"]

MAX_BYTES = 1_000_000  # a document over 1 MB is refused
MAX_ALIASES = 100  # more aliases than this is refused
MAX_EXPANDED = 100_000  # values reached a second time through aliases
MAX_DEPTH = 50  # lists and mappings nested deeper than this are refused
MAX_INT = 2**63 - 1  # a larger integer would overflow a float or an int64 downstream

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


def join_path(path: str, key: object) -> str:
    return f"{path}.{key}" if path else str(key)


def raise_problems(problems: Iterable[Problem]) -> None:
    problems = list(problems)
    if problems:
        raise ConfigError(problems)


def hint(name: str, options: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, options, n=1)
    if close:
        return f" (did you mean '{close[0]}'?)"
    if len(options) <= 8:
        return f" (known: {', '.join(options) or 'none'})"
    return ""


def shown(value: object) -> str:
    """A scalar as it would be written in YAML (a long one cut short)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    return _short(repr(value))


def _short(text: str, size: int = 40) -> str:
    return text if len(text) <= size else f"{text[:size - 13]}... ({len(text)} chars)"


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
        self.aliases = self.depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent):
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested more than {MAX_DEPTH} levels deep",
                    self.peek_event().start_mark)
            try:
                return super().compose_node(parent, index)
            finally:
                self.depth -= 1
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
            if self.expanded > MAX_EXPANDED:  # blame the top-level entry being built
                top = path.split(".")[0]
                where = self.doc.keys.get(top) or self.mark(node.start_mark)
                self.problems.append(Problem(*where, top, f"aliases expand to over "
                                             f"{MAX_EXPANDED} values"))
                raise ConfigError(self.problems)
        self.seen.add(id(node))
        self.doc.values[path] = self.mark(node.start_mark)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        if len(self.open) >= MAX_DEPTH:  # aliases inside aliases nest deeper than the text
            self.fail(node.start_mark, path, f"nested more than {MAX_DEPTH} levels deep "
                      "(through aliases)")
            raise ConfigError(self.problems)
        self.open.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode) and node.tag == SEQ:
                return [self.build(child, join_path(path, i)) for i, child in enumerate(node.value)]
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
                if len(text.lstrip("+-0")) > len(str(MAX_INT)) or abs(int(text)) > MAX_INT:
                    self.fail(node.start_mark, path, f"integer {_short(text)} is too large "
                              "(beyond 2**63 - 1)")
                    return _BAD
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
            message = f"'{_short(text)}' is not a valid {tag.removeprefix(_T)}"
        else:
            message = f"unsupported tag '{tag.replace(_T, '!!')}'"
        self.fail(node.start_mark, path, message)
        return _BAD

    def key(self, node: yaml.Node, path: str) -> str | None:
        if not isinstance(node, yaml.ScalarNode):
            self.fail(node.start_mark, path, "a key must be text, not a list or mapping")
            return None
        key = self.scalar(node, join_path(path, node.value))
        if key is _BAD:
            return None
        if not isinstance(key, str):
            self.fail(node.start_mark, join_path(path, node.value), f"key {node.value} must be "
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
            key_path = join_path(path, key)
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
                key_path = join_path(path, key)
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
        raise_problems(sorted(once.values(), key=lambda p: (p.line, p.col)))
    return doc


def not_a_file(path: str | os.PathLike[str]) -> str | None:
    """Why `path` is no regular file to read, in a few words ("no such file", "a FIFO (named
    pipe), not a file", "a symbolic link loop", ...), or None when it is one. A FIFO is never
    opened: reading one waits for a writer."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return "no such file" if not os.path.islink(path) else "a symbolic link to nothing"
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "a symbolic link loop, not a file"
        return f"cannot read file: {exc.strerror}"
    for test, what in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISSOCK, "a socket"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device")):
        if test(mode):
            return f"{what}, not a file"
    return None


def read_bounded(file: str, limit: int, shown: str) -> bytes:
    """The bytes of ``file``, read no further than ``limit`` + 1: ConfigError when it is no
    regular file (`not_a_file`), cannot be read or holds more than ``limit`` bytes (``shown``,
    e.g. "1 MB")."""
    why = not_a_file(file)
    if why is not None:
        raise ConfigError([Problem(file, 1, 1, "", why)])
    try:
        with open(file, "rb") as handle:
            raw = handle.read(limit + 1)
            size = max(os.fstat(handle.fileno()).st_size, len(raw))
    except OSError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"cannot read file: {exc.strerror}")]) from None
    if len(raw) > limit:
        raise ConfigError([Problem(file, 1, 1, "", f"file is over {shown} ({size} bytes)")])
    return raw


def load_yaml(path: str | os.PathLike[str]) -> Document:
    """Read and parse one YAML file (UTF-8, at most 1 MB)."""
    file = os.fspath(path)
    raw = read_bounded(file, MAX_BYTES, "1 MB")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - raw.rfind(b"\n", 0, exc.start)
        raise ConfigError([Problem(file, line, col, "", "file is not UTF-8 text")]) from None
    return parse_yaml(text, file)
