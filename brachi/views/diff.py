"""Two behaviour trees side by side, what changed highlighted (``brachi diff``).

The comparison is :func:`brachi.config.diff.diff_trees`; this module only draws it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from rich.console import Group
from rich.table import Table
from rich.text import Text

from brachi.config import BehaviourTree, load_behaviour, load_yaml
from brachi.config.diff import BehaviourDiff, TreeDiff, align_knots

__all__ = ["behaviour_tree", "render"]

CHANGED, ADDED, REMOVED = "bold yellow", "bold green", "bold red"
MAX_ROWS = 12  # knot rows shown whole; a longer behaviour shows its changes with neighbours


def behaviour_tree(path: Path) -> BehaviourTree:
    """The behaviour tree of a behaviour file, or of the file a scenario's `behaviour:` names."""
    data = load_yaml(path).data
    if isinstance(data, dict) and isinstance(data.get("behaviour"), str):
        path = Path(os.path.normpath(path.parent / data["behaviour"]))
    return load_behaviour(path)


def _v(value: Any) -> str:
    """A value as exactly as the YAML gave it: shortest round-trip floats."""
    if value is None:
        return "-"
    if isinstance(value, list):
        return "[" + ", ".join(_v(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_v(v)}" for k, v in value.items()) + "}"
    return repr(value) if isinstance(value, float) else str(value)


def render(result: TreeDiff, ta: BehaviourTree, tb: BehaviourTree, name_a: str,
           name_b: str) -> Group:
    """The whole diff: a headline, the behaviours side by side, each changed behaviour's
    knots side by side, then everything else that differs."""
    parts: list[Any] = [_headline(result, name_a, name_b), _overview(result, ta, tb)]
    for beh in result.behaviours:
        if beh.status == "changed":
            parts.append(_behaviour(beh, ta, tb))
    other = _other(result)
    if other is not None:
        parts.append(other)
    return Group(*parts)


def _headline(result: TreeDiff, name_a: str, name_b: str) -> Text:
    counts = {s: sum(b.status == s for b in result.behaviours)
              for s in ("changed", "added", "removed")}
    said = ", ".join(f"{n} {s}" for s, n in counts.items() if n) or "no behaviour differs"
    text = Text.assemble(("A ", "bold"), f"{name_a} ({result.a})", ("  B ", "bold"),
                         f"{name_b} ({result.b})\n")
    text.append("the same" if result.same else f"behaviours: {said}",
                style="green" if result.same else "bold")
    return text


def _cell(beh: Any, marks: set[str]) -> Text:
    """One side of a behaviour in the overview: group, coefficients, onset, knot count; the
    parts in ``marks`` highlighted."""
    if beh is None:
        return Text("-", style="dim")
    items = [("group", beh.group), ("amplitude", "r: " + (" x ".join(beh.amplitude) or "-")),
             ("timing", "t: " + (beh.timing or "-")), ("onset", f"onset {beh.onset_time!r} s"),
             ("knots", f"{len(beh.knots)} knots")]
    text = Text()
    for i, (key, value) in enumerate(items):
        text.append(" · " if i else "")
        text.append(value, style=CHANGED if key in marks else "")
    return text


def _overview(result: TreeDiff, ta: BehaviourTree, tb: BehaviourTree) -> Table:
    """Every behaviour of B (then those only A has), A's and B's side by side."""
    table = Table(title="behaviours, A | B", title_justify="left")
    table.add_column("coordinator / behaviour", overflow="fold")
    table.add_column("", overflow="fold")
    table.add_column("A", overflow="fold")
    table.add_column("B", overflow="fold")
    found = {(d.coordinator, d.name): d for d in result.behaviours}
    names = [(c, n) for c, coord in tb.coordinators.items() for n in coord.behaviours]
    names += [(d.coordinator, d.name) for d in result.behaviours if d.status == "removed"]
    shown = None
    for cname, bname in sorted(names, key=lambda cb: _order(ta, tb).index(cb[0])):
        if cname != shown:
            table.add_row(Text(cname, style="bold cyan"), "", "", "")
            shown = cname
        d = found.get((cname, bname))
        marks = {c.path for c in d.fields} if d else set()
        if d is not None and d.knots:
            marks.add("knots")
        if d is not None and d.joints:
            marks.add("group")
        status, style = {None: ("same", "dim"), "changed": ("changed", CHANGED),
                         "added": ("added", ADDED), "removed": ("removed", REMOVED)}[
            d.status if d else None]
        right = (Text("same", style="dim") if d is None
                 else _cell(_get(tb, cname, bname), marks))
        table.add_row(Text("  " + bname), Text(status, style=style),
                      _cell(_get(ta, cname, bname), marks), right,
                      style="dim" if d is None else "")
    return table


def _order(ta: BehaviourTree, tb: BehaviourTree) -> list[str]:
    """Coordinator names: B's, then those only A has."""
    return [*tb.coordinators, *(c for c in ta.coordinators if c not in tb.coordinators)]


def _get(tree: BehaviourTree, cname: str, bname: str) -> Any:
    coord = tree.coordinators.get(cname)
    return coord.behaviours.get(bname) if coord is not None else None


def _behaviour(d: BehaviourDiff, ta: BehaviourTree, tb: BehaviourTree) -> Group:
    """A changed behaviour: its field changes, then its knots, A -> B where they differ."""
    ba, bb = _get(ta, d.coordinator, d.name), _get(tb, d.coordinator, d.name)
    lines: list[Any] = []
    for c in d.fields:
        unit = " s" if c.path == "onset" else ""
        lines.append(Text.assemble(f"  {c.path}: ", (f"{_v(c.old)}{unit}", REMOVED), " -> ",
                                   (f"{_v(c.new)}{unit}", ADDED)))
    if d.joints is not None:
        lines.append(Text.assemble(f"  joints of group '{bb.group}': ", (_v(d.joints.old),
                                   REMOVED), " -> ", (_v(d.joints.new), ADDED)))
    title = Text.assemble("\n", (d.coordinator, "bold cyan"), " / ", (d.name, "bold"), ": ",
                          ("changed", CHANGED), " (knots: A -> B where they differ; t in s, "
                          "angles in rad)" if d.knots else "")
    if not d.knots:
        return Group(title, *lines)
    channels = [*bb.knots[0].angles, *(c for c in ba.knots[0].angles
                                       if c not in bb.knots[0].angles)]
    table = Table(box=None, padding=(0, 1), header_style="dim")
    table.add_column("knot", justify="right", overflow="fold")
    table.add_column("t (s)", justify="right", overflow="fold")
    for ch in channels:
        table.add_column(ch, justify="right", overflow="fold")
    changes = {(k.a, k.b): k for k in d.knots}
    rows = align_knots(ba.knots, bb.knots)
    near = {i + j for i, row in enumerate(rows) if row in changes for j in (-1, 0, 1)}
    hidden = False
    for i, (ia, ib) in enumerate(rows):
        if len(rows) > MAX_ROWS and i not in near:  # a long behaviour: changes and neighbours
            hidden = True
            continue
        if hidden:
            table.add_row("...", *[""] * (1 + len(channels)), style="dim")
            hidden = False
        ka = ba.knots[ia] if ia is not None else None
        kb = bb.knots[ib] if ib is not None else None
        k = changes.get((ia, ib))
        label = f"{ia}" if ib is None else f"{ib}" if ia is None or ia == ib else f"{ia} -> {ib}"
        if k is None:  # the same in A and B
            table.add_row(label, _v(ka.t), *(_v(ka.angles.get(ch)) for ch in channels),
                          style="dim")
        elif k.status != "changed":  # a knot only one side has
            knot, mark, style = (kb, "+", ADDED) if k.status == "added" else (ka, "-", REMOVED)
            table.add_row(Text(f"{mark} {label}", style=style), Text(_v(knot.t), style=style),
                          *(Text(_v(knot.angles.get(ch)), style=style) for ch in channels))
        else:
            table.add_row(label, _pair(ka.t, kb.t),
                          *(_pair(ka.angles.get(ch), kb.angles.get(ch)) for ch in channels))
    if hidden:
        table.add_row("...", *[""] * (1 + len(channels)), style="dim")
    return Group(title, *lines, table)


def _pair(old: Any, new: Any) -> Text:
    """One value, or ``old -> new`` highlighted where A and B differ."""
    if old == new:
        return Text(_v(old))
    return Text.assemble((_v(old), REMOVED), " -> ", (_v(new), ADDED))


def _other(result: TreeDiff) -> Group | None:
    """Joint groups, coordinators and settings that differ, one line each."""
    lines: list[Any] = []
    for c in [*result.groups, *result.coordinators, *result.settings]:
        if c.path == "description":
            lines.append(Text("  description: changed"))
            continue
        if c.old is None or c.new is None:
            word, style, value = ("added", ADDED, c.new) if c.old is None else (
                "removed", REMOVED, c.old)
            lines.append(Text.assemble(f"  {c.path}: ", (word, style), f" {_v(value)}"))
        else:
            lines.append(Text.assemble(f"  {c.path}: ", (_v(c.old), REMOVED), " -> ",
                                       (_v(c.new), ADDED)))
    if not lines:
        return None
    return Group(Text("\nalso different (A -> B):", style="bold"), *lines)

