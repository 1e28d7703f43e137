"""``extends``: a behaviour file that starts from another and redefines a few parts of it.

A file that says ``extends: overhand.yaml`` (a path relative to that file) starts from the
resolved parent (which must be a complete behaviour file itself) and may give:

- ``name``, ``description``, ``end``: replace the parent's;
- ``posture``: entries replace or add the parent's, joint by joint;
- ``joint_groups``: entries replace (a whole group: all its channels) or add groups; an added
  group must be used by some behaviour (so a misspelt name cannot pass unnoticed);
- ``coordinators.<name>``: the parent's coordinator of that name, with ``start`` and
  ``release`` replaced if given and ``behaviours.<name>`` each replacing the parent's
  behaviour of that name whole (its group, knots, coefficients, onset).

A coordinator or behaviour name the parent does not have is an error, unless the entry says
``new: true``: then it is added (a new behaviour after the coordinator's others, a new
coordinator after the parent's last). Nothing can be removed. Cycles are errors.

Every resolved value keeps the position it was written at, in whichever file, so validation
errors point at the right file and ``brachi tree`` can say what is inherited.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from brachi.config.errors import Problem
from brachi.config.yamldoc import Document, Mark, hint, join_path, not_a_file, raise_problems

__all__ = ["Origin", "merge", "origins_of", "parent_of"]

KEY = "extends"
NEW = "new"


@dataclass(frozen=True)
class Origin:
    """Where a resolved value was written (1-based line and column of its key).

    ``redefines`` is the file whose value it replaced, or None when nothing was replaced
    (the value is new here, or its file extends nothing).
    """

    file: str
    line: int
    col: int
    redefines: str | None = None


def _subpaths(doc: Document, key_path: str, data: Any) -> Iterable[str]:
    """The paths ``origins_of`` tracks under the value ``data`` written at ``key_path``."""
    yield key_path
    parts = key_path.split(".")
    if parts == ["coordinators"] and isinstance(data, dict):
        for cname, coord in data.items():
            yield from _subpaths(doc, join_path(key_path, cname), coord)
    elif len(parts) == 2 and parts[0] == "coordinators" and isinstance(data, dict):
        for key in ("start", "release"):
            if key in data:
                yield join_path(key_path, key)
        if isinstance(data.get("behaviours"), dict):
            for bname in data["behaviours"]:
                yield join_path(key_path, f"behaviours.{bname}")
    elif parts[0] in ("joint_groups", "posture") and len(parts) == 1 and isinstance(data, dict):
        for name in data:
            yield join_path(key_path, name)


def origins_of(doc: Document) -> dict[str, Origin]:
    """Origin of each tracked path of a file that extends nothing: ``name``, ``description``,
    ``end``, ``posture.<joint>``, ``joint_groups.<group>``, ``coordinators.<c>`` (and its
    ``start``, ``release`` and ``behaviours.<b>``)."""
    out: dict[str, Origin] = {}
    if isinstance(doc.data, dict):
        for key, value in doc.data.items():
            for path in _subpaths(doc, key, value):
                out[path] = Origin(*doc.where(path, key=True))
    return out


def parent_of(doc: Document, stack: Iterable[str] = ()) -> str | None:
    """The path of the file ``doc`` extends (relative paths resolved from ``doc``'s folder),
    or None. ``stack`` holds the files (as given) that extend ``doc``, for cycle errors."""
    if not isinstance(doc.data, dict) or KEY not in doc.data:
        return None
    value = doc.data[KEY]
    if not isinstance(value, str) or not value.strip():
        raise_problems([doc.problem(KEY, "must be the path of a behaviour file, relative to this "
                            f"file, got {value!r}")])
    parent = os.path.normpath(os.path.join(os.path.dirname(doc.file), value))
    chain = [*stack, doc.file]
    seen = [os.path.realpath(f) for f in chain]
    if os.path.realpath(parent) in seen:
        here = os.path.dirname(doc.file) or "."
        loop = [os.path.relpath(f, here) for f in chain[seen.index(os.path.realpath(parent)):]]
        raise_problems([doc.problem(KEY, "cycle: " + " extends ".join([*loop, loop[0]]))])
    why = not_a_file(parent)
    if why is not None:
        raise_problems([doc.problem(KEY, f"no such file '{parent}'" if why == "no such file"
                                    else f"'{parent}' is {why}")])
    return parent


class _Merge:
    """The child's entries laid over a copy of the parent, positions and origins kept."""

    def __init__(self, parent: Document, origins: dict[str, Origin], child: Document) -> None:
        self.child = child
        self.shown = str(child.data[KEY])  # the parent as the child names it
        self.out = Document(child.file, copy.deepcopy(parent.data), dict(parent.values),
                            dict(parent.keys))
        self.out.values[""] = child.values.get("", Mark(child.file, 1, 1))
        self.origins = dict(origins)
        self.problems: list[Problem] = []

    def put(self, path: str, value: Any, container: dict[str, Any], key: str,
            *, new: bool = False) -> None:
        """``container[key] = value`` (the child's value at ``path``), replacing the parent's
        positions and origins under ``path`` by the child's."""
        old = self.origins.get(path)
        container[key] = value
        for table, mine in ((self.out.values, self.child.values),
                            (self.out.keys, self.child.keys)):
            for p in [p for p in table if p == path or p.startswith(path + ".")]:
                del table[p]
            table.update((p, m) for p, m in mine.items()
                         if (p == path or p.startswith(path + ".")) and not _is_new_key(p, path))
        for p in [p for p in self.origins if p == path or p.startswith(path + ".")]:
            del self.origins[p]
        redefines = None if new or old is None else old.file
        for p in _subpaths(self.child, path, value):
            self.origins[p] = Origin(*self.child.where(p, key=True), redefines=redefines)

    def named(self, path: str, what: str, value: Any, parent: dict[str, Any]) -> bool | None:
        """Whether the child's entry ``path`` redefines (False) or adds (True) a ``what``
        of ``parent``; None after recording why it does neither."""
        name = path.rpartition(".")[2]
        new = value.pop(NEW, False) if isinstance(value, dict) else False
        if not isinstance(new, bool):
            self.problems.append(self.child.problem(join_path(path, NEW),
                                                    f"must be true or false, got {new!r}"))
            return None
        if new and name in parent:
            self.problems.append(self.child.problem(
                path, f"{what} '{name}' is already in {self.shown}: remove '{NEW}: true' to "
                "redefine it", key=True))
            return None
        if not new and name not in parent:
            self.problems.append(self.child.problem(
                path, f"no {what} '{name}' in {self.shown} to redefine"
                + hint(name, list(parent)) + f"; to add one, give it '{NEW}: true'", key=True))
            return None
        return new

    def coordinators(self, data: dict[str, Any]) -> None:
        mine = self.out.data["coordinators"]
        for cname, coord in data.items():
            path = f"coordinators.{cname}"
            new = self.named(path, "coordinator", coord, mine)
            if new is None:
                continue
            if new or not isinstance(coord, dict):
                self.put(path, coord, mine, cname, new=new)
                continue
            for key, value in coord.items():
                if key == "behaviours" and isinstance(value, dict):
                    self.behaviours(path, value, mine[cname]["behaviours"])
                else:
                    self.put(join_path(path, key), value, mine[cname], key)

    def behaviours(self, cpath: str, data: dict[str, Any], mine: dict[str, Any]) -> None:
        for bname, beh in data.items():
            path = f"{cpath}.behaviours.{bname}"
            new = self.named(path, "behaviour", beh, mine)
            if new is not None:
                self.put(path, beh, mine, bname, new=new)

    def run(self) -> tuple[Document, dict[str, Origin]]:
        data = self.out.data
        added_groups = []
        for key, value in self.child.data.items():
            if key == KEY:
                continue
            if key == "coordinators" and isinstance(value, dict):
                self.coordinators(value)
            elif key in ("joint_groups", "posture") and isinstance(value, dict):
                for name, entry in value.items():
                    if key == "joint_groups" and name not in data[key]:
                        added_groups.append(name)
                    self.put(f"{key}.{name}", entry, data[key], name, new=name not in data[key])
            else:
                self.put(key, value, data, key)
        used = {b.get("group") for c in data["coordinators"].values() if isinstance(c, dict)
                for b in (c.get("behaviours") or {}).values() if isinstance(b, dict)}
        known = [g for g in data["joint_groups"] if g not in added_groups]
        for name in added_groups:
            if name not in used:
                self.problems.append(self.child.problem(
                    f"joint_groups.{name}", f"joint group '{name}' is not in {self.shown} and "
                    "no behaviour uses it" + hint(name, known), key=True))
        raise_problems(self.problems)
        return self.out, self.origins


def _is_new_key(path: str, root: str) -> bool:
    """``path`` is the ``new`` flag of the entry at ``root`` (dropped from the result)."""
    return path == f"{root}.{NEW}"


def merge(parent: Document, origins: dict[str, Origin],
          child: Document) -> tuple[Document, dict[str, Origin]]:
    """The child's entries over the resolved, valid ``parent`` (with its ``origins``).

    Returns the merged document (positions from both files) and the origin of each tracked
    path. Raises :class:`ConfigError` for names the parent does not have, at the child's line.
    """
    return _Merge(parent, origins, child).run()
