"""Notes for ``brachi tree`` on a behaviour file that extends another: where each part is from.

Each behaviour, joint group and coordinator is marked ``inherited from overhand.yaml``,
``redefined in sidehand.yaml`` or ``new in sidehand.yaml`` (paths relative to the folder of the
behaviour file shown). A file that extends nothing gets no marks.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from rich.markup import escape

from brachi.config import load_behaviour_with_origins, load_yaml

__all__ = ["coordinator_note", "note", "origin_marks"]


def origin_marks(file: str | os.PathLike[str]) -> dict[str, str]:
    """Dotted path (as in :func:`brachi.config.load_behaviour_with_origins`) -> where it comes
    from, for the behaviour file ``file`` is, or names (a scenario's ``behaviour:``); empty
    when that file extends nothing. Raises ConfigError for bad input."""
    path = os.fspath(file)
    data = load_yaml(path).data
    if isinstance(data, dict) and isinstance(data.get("behaviour"), str):
        path = os.path.normpath(os.path.join(os.path.dirname(path), data["behaviour"]))
    _, origins = load_behaviour_with_origins(path)
    if all(o.file == path for o in origins.values()):
        return {}
    here = os.path.dirname(path)
    me = Path(path).name
    marks = {}
    for key, origin in origins.items():
        if origin.file != path:
            marks[key] = f"inherited from {os.path.relpath(origin.file, here or '.')}"
        elif origin.redefines is not None:
            marks[key] = f"redefined in {me}"
        else:
            marks[key] = f"new in {me}"
    return marks


def note(marks: Mapping[str, str], path: str) -> str:
    """Rich markup to append to the line showing ``path``: its mark, dimmed, or ''."""
    return f"  [dim]({escape(marks[path])})[/]" if path in marks else ""


def coordinator_note(marks: Mapping[str, str], name: str) -> str:
    """The mark of coordinator ``name``: its start and release where this file sets them,
    else the coordinator's own mark."""
    base = f"coordinators.{name}"
    here = [f"{key} set in {marks[f'{base}.{key}'].rpartition(' in ')[2]}"
            for key in ("start", "release")
            if not marks.get(f"{base}.{key}", "inherited").startswith("inherited")]
    if here and not marks.get(base, "").startswith("new"):
        return f"  [dim]({escape('; '.join(here))})[/]"
    return note(marks, base)
