"""The behaviour tree as a rich Tree (``brachi tree``), with notes on a behaviour file that
extends another: where each part is from.

Each behaviour, joint group and coordinator is marked ``inherited from overhand.yaml``,
``redefined in sidehand.yaml`` or ``new in sidehand.yaml`` (paths relative to the folder of the
behaviour file shown). A file that extends nothing gets no marks.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from rich.markup import escape
from rich.table import Table
from rich.tree import Tree

from brachi.config import BehaviourTree, load_behaviour_with_origins, load_yaml

__all__ = ["coordinator_note", "note", "origin_marks", "tree_view"]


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


def tree_view(tree: BehaviourTree, learned: set[str],
              marks: Mapping[str, str] | None = None) -> Tree:
    """Rich tree; coefficients the scenario learns are shown in bold, `marks` (dotted path ->
    'inherited from ...', see `origin_marks`) after the parts they name."""
    marks = marks or {}
    root = Tree(f"[bold]{tree.name}[/]  (end {tree.end:g} s)")
    windows = tree.windows()
    for cname, coord in tree.coordinators.items():
        t0, t1 = windows[cname]
        release = f", releases the {coord.release}" if coord.release != "none" else ""
        node = root.add(f"[bold cyan]{cname}[/]  start {coord.start:g} s, "
                        f"window [{t0:g}, {t1:g}) s{release}" + coordinator_note(marks, cname))
        for bname, beh in coord.behaviours.items():
            leaf = node.add(f"[bold]{bname}[/]  group '{beh.group}'"
                            + note(marks, f"coordinators.{cname}.behaviours.{bname}"))
            channels = tree.joint_groups[beh.group]
            leaf.add("joints: " + "; ".join(f"{ch} -> {', '.join(js)}"
                                            for ch, js in channels.items())
                     + note(marks, f"joint_groups.{beh.group}"))
            leaf.add(_coefficient_line(beh.amplitude, beh.timing, beh.onset_time,
                                       beh.onset is None, learned))
            leaf.add(_knot_table(beh.knots, list(channels)))
    return root


def _coefficient_line(amplitude: list[str], timing: str | None, onset: float, default: bool,
                      learned: set[str]) -> str:
    def show(name: str) -> str:
        return f"[bold magenta]{name}[/]" if name in learned else name

    amp = " x ".join(show(n) for n in amplitude) or "-"
    onset_text = f"{onset:g} s" + (" (default: mid-knots)" if default else "")
    return (f"coefficients: amplitude {amp}, timing {show(timing) if timing else '-'}, "
            f"onset {onset_text}")


def _knot_table(knots: list, channels: list[str]) -> Table:
    table = Table(title=None, box=None, padding=(0, 1), show_edge=False, header_style="dim")
    table.add_column("t (s)", justify="right")
    for channel in channels:
        table.add_column(f"{channel} (rad)", justify="right")
    for knot in knots:
        table.add_row(f"{knot.t:.2f}", *(f"{knot.angles[c]:+.3f}" for c in channels))
    return table
