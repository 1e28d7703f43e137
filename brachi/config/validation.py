"""Data meets a model: pydantic's errors as `Problem`s at their file, line and column, in
brachi's words."""

from __future__ import annotations

import difflib
import re
import types
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel, ValidationError

from brachi.config.errors import ConfigError, Problem
from brachi.config.yamldoc import Document, join_path, raise_problems, shown

__all__ = ["SET", "bare_annotation", "error_message", "validate_model"]

SET = "--set"  # the file name of problems in --set overrides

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
        ann = bare_annotation(ann)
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
    ann = bare_annotation(ann)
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


def bare_annotation(ann: Any) -> Any:
    """``ann`` without ``Annotated`` metadata and without ``None`` in a union."""
    if typing.get_origin(ann) is typing.Annotated:
        return bare_annotation(typing.get_args(ann)[0])
    if typing.get_origin(ann) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(ann) if a is not type(None)]
        return bare_annotation(args[0]) if len(args) == 1 else typing.Union[tuple(args)]  # noqa: UP007
    return ann
