"""``--set KEY=VALUE`` overrides: each checked against the models' keys and placed in the
document, its problems at ``--set:N:COL``."""

from __future__ import annotations

import copy
import types
import typing
from collections.abc import Iterable, Sequence
from dataclasses import replace
from typing import Any

from pydantic import BaseModel

from brachi.config.errors import ConfigError, Problem
from brachi.config.models import Scenario
from brachi.config.validation import SET, bare_annotation
from brachi.config.yamldoc import Document, Mark, hint, parse_yaml, raise_problems

__all__ = ["SET", "apply_overrides", "regroup_overrides"]


def _no_key(part: str, prefix: Sequence[str], options: Iterable[str]) -> str:
    where = f"'{'.'.join(prefix)}'" if prefix else "the file"
    return f"no such key '{part}' in {where}" + hint(part, list(options))


def _find_field(ann: Any, node: Any, parts: Sequence[str], at: int = 0) -> tuple[int, str] | None:
    """None if ``parts[at:]`` names a field of type ``ann`` (data ``node``), else the index of
    the first part that does not and why."""
    for i in range(at, len(parts)):
        part, prefix, ann = parts[i], parts[:i], bare_annotation(ann)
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
