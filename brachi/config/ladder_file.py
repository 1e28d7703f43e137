"""A ladder file: a YAML file read for its `ladder:` alone, and a scenario put on it.

`brachi learn SCENARIO --ladder FILE` learns the scenario on FILE's ladder in place: the
scenario document gets FILE's `ladder:` node (with FILE's own line and column for every
value, so a problem the scenario's checks find there is reported in FILE) and
`continuous.moves` set to every move the ladder has after its start bar. `brachi replay
--ladder FILE` crosses one. A ladder file is a scenario file too, or a file with `ladder:`
alone (`brachi ladder random` writes those).
"""

from __future__ import annotations

import copy
import os

from pydantic import BaseModel, ConfigDict

from brachi.config.ladder import LadderSpec
from brachi.config.validation import validate_model
from brachi.config.yamldoc import Document, load_yaml

__all__ = ["load_ladder", "on_ladder"]


class _LadderFile(BaseModel):
    """A file read for its `ladder:` alone (a scenario file, or one with only that key)."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    ladder: LadderSpec


def load_ladder(path: str | os.PathLike[str]) -> LadderSpec:
    """The `ladder:` of a YAML file (a scenario file's, or a file with that key alone),
    validated as a scenario's; ConfigError at its file:line:col otherwise."""
    return _checked(load_yaml(path))


def _checked(doc: Document) -> LadderSpec:
    return validate_model(_LadderFile, doc).ladder


def on_ladder(doc: Document, path: str | os.PathLike[str]) -> Document:
    """The scenario document `doc` on the ladder of the file at `path` (validated first:
    ConfigError at its place), learning every move from the ladder's start bar to its last
    bar (`continuous.moves`, marked at the file's `ladder:` key)."""
    ladder_doc = load_yaml(path)
    ladder = _checked(ladder_doc)
    data = copy.deepcopy(doc.data) if isinstance(doc.data, dict) else {}
    data["ladder"] = copy.deepcopy(ladder_doc.data["ladder"])
    continuous = data.get("continuous")
    data["continuous"] = {**(continuous if isinstance(continuous, dict) else {}),
                          "moves": ladder.count - 1 - ladder.start}
    values = {k: v for k, v in doc.values.items() if not _under(k, "ladder")}
    keys = {k: v for k, v in doc.keys.items() if not _under(k, "ladder")}
    values.update((k, v) for k, v in ladder_doc.values.items() if _under(k, "ladder"))
    keys.update((k, v) for k, v in ladder_doc.keys.items() if _under(k, "ladder"))
    mark = ladder_doc.keys.get("ladder", ladder_doc.where("ladder"))
    values["continuous.moves"] = keys["continuous.moves"] = mark
    values.setdefault("continuous", mark)
    return Document(doc.file, data, values, keys)


def _under(path: str, root: str) -> bool:
    return path == root or path.startswith(root + ".")
