"""JSON files of a run folder: read within a size bound, parsed, and checked against a
record model, each problem at ``PATH:LINE:COL: field: message`` (a syntax error at its line
and column, a schema error at its value's place)."""

from __future__ import annotations

import json
import os
from typing import Any

from pydantic import BaseModel, ValidationError

from brachi.config import ConfigError, Problem
from brachi.config.loader import error_message
from brachi.config.yamldoc import Document, parse_yaml, read_bounded

__all__ = ["MAX_JSON_BYTES", "json_places", "json_problem", "parse_json", "problem", "read_json",
           "validate_json"]

MAX_JSON_BYTES = 256_000_000  # a run of 10 000 trials writes about 35 MB of result.json


def problem(file: str, line: int, col: int, path: str, message: str) -> ConfigError:
    return ConfigError([Problem(file, line, col, path, message)])


def parse_json(text: str, file: str, line: int = 1) -> Any:
    """JSON data of ``text`` (line ``line`` of ``file``); ConfigError at the error's place."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise problem(file, line + err.lineno - 1, err.colno, "",
                       f"not JSON: {err.msg}") from None
    except RecursionError:
        raise problem(file, line, 1, "", "not JSON brachi reads: nested too deep") from None
    except ValueError as err:  # an integer of thousands of digits
        raise problem(file, line, 1, "", f"not JSON brachi reads: {err}") from None


def read_json(path: str | os.PathLike[str]) -> Any:
    """A JSON file's data: ConfigError when it is missing, over MAX_JSON_BYTES, not UTF-8 or
    not JSON."""
    file = os.fspath(path)
    if not os.path.isfile(file):
        raise problem(file, 1, 1, "", "not found: give a run folder written by `brachi learn`")
    raw = read_bounded(file, MAX_JSON_BYTES, f"{MAX_JSON_BYTES // 1_000_000} MB")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise problem(file, raw.count(b"\n", 0, err.start) + 1, 1, "",
                       "file is not UTF-8 text") from None
    return parse_json(text, file)


def validate_json(model: type[BaseModel], data: Any, file: str, line: int = 1,
                  text: str | None = None) -> BaseModel:
    """``data`` checked against ``model``; ConfigError naming each field, at its value's
    place in ``text`` (the JSON ``data`` came from, starting at ``line``; the whole file when
    not given) where that can be told, else at ``file:line:1``."""
    if not isinstance(data, dict):
        raise problem(file, line, 1, "", f"must be a JSON object (a mapping), got "
                       f"{type(data).__name__ if data is not None else 'null'}")
    try:
        return model.model_validate(data)
    except ValidationError as err:
        places = json_places(file, line, text)
        problems = []
        for e in err.errors(include_url=False):
            path = ".".join(str(p) for p in e["loc"])
            message = error_message(e)
            problems.append(places.problem(path, message, key=e["type"] == "extra_forbidden")
                            if places is not None else Problem(file, line, 1, path, message))
        raise ConfigError(problems) from None


def json_places(file: str, line: int, text: str | None) -> Document | None:
    """Where each value of a JSON text is (JSON is YAML to brachi's reader, which keeps
    positions), or None where that cannot be told: a text over the reader's 1 MB, a file
    gone, or JSON the YAML reader takes otherwise."""
    try:
        if text is None:
            with open(file, encoding="utf-8") as handle:
                text = handle.read(1_000_001)
        return parse_yaml(text, file, line=line) if len(text) <= 1_000_000 else None
    except (OSError, UnicodeDecodeError, ConfigError):
        return None


def json_problem(file: str, path: str, message: str) -> Problem:
    """A problem of the value at ``path`` of a JSON file, at its line and column (1:1 where
    that cannot be told)."""
    places = json_places(file, 1, None)
    return places.problem(path, message) if places is not None else \
        Problem(file, 1, 1, path, message)
