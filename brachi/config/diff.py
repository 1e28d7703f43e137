"""What changed between two behaviour trees: behaviours, their knots, timings and groups.

Both trees are taken resolved (``extends`` applied), so a file that extends another compares
as the tree it makes. Values compare exactly (a diff reports any change, however small).

A behaviour is matched by coordinator and name. It is *changed* when its group, amplitude or
timing coefficients, onset (the effective one, s), knots, or the joints its group drives
differ. Knots are aligned by their times (:class:`difflib.SequenceMatcher`); knots that
replace others one for one are paired, so a knot moved in time reads as one changed knot.
"""

from __future__ import annotations

import difflib
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from brachi.config.models import Behaviour, BehaviourTree, Coordinator

__all__ = [
    "BehaviourDiff",
    "Change",
    "KnotChange",
    "TreeDiff",
    "align_knots",
    "diff_knots",
    "diff_trees",
]

Status = Literal["added", "removed", "changed"]


@dataclass(frozen=True)
class Change:
    """One value at ``path`` (dotted, as in the YAML): ``old`` in A, ``new`` in B; None where
    one side does not have it."""

    path: str
    old: Any
    new: Any


@dataclass(frozen=True)
class KnotChange:
    """A knot of A (index ``a``) against one of B (index ``b``); ``a`` is None for a knot only
    B has, ``b`` None for one only A has. ``t`` is (A's, B's) time in s, ``angles`` maps each
    channel whose angle differs to (A's, B's) angle in rad (None where a side lacks it)."""

    a: int | None
    b: int | None
    t: tuple[float | None, float | None]
    angles: dict[str, tuple[float | None, float | None]] = field(default_factory=dict)

    @property
    def status(self) -> Status:
        return "added" if self.a is None else "removed" if self.b is None else "changed"


@dataclass(frozen=True)
class BehaviourDiff:
    """A behaviour only A has (``removed``), only B has (``added``), or that differs
    (``changed``: ``fields`` lists group, amplitude, timing and onset changes, ``joints``
    the channel -> joints mapping of its group when that differs, ``knots`` the knots that
    differ)."""

    coordinator: str
    name: str
    status: Status
    fields: list[Change] = field(default_factory=list)
    joints: Change | None = None
    knots: list[KnotChange] = field(default_factory=list)

    @property
    def path(self) -> str:
        return f"coordinators.{self.coordinator}.behaviours.{self.name}"


@dataclass(frozen=True)
class TreeDiff:
    """Everything that differs between tree A and tree B.

    ``settings``: name, description, end (s) and posture entries (rad); ``groups``: joint
    groups added, removed or with other channels or joints; ``coordinators``: coordinators
    added or removed (old or new None; the other side's start, release and behaviour names),
    and changed starts (s) and releases; ``behaviours``: in B's order, then the ones only A
    has.
    """

    a: str
    b: str
    settings: list[Change] = field(default_factory=list)
    groups: list[Change] = field(default_factory=list)
    coordinators: list[Change] = field(default_factory=list)
    behaviours: list[BehaviourDiff] = field(default_factory=list)

    @property
    def same(self) -> bool:
        """The trees make the same motion and say the same things."""
        return not (self.settings or self.groups or self.coordinators or self.behaviours)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready (pairs as lists): every field, and each knot's status."""
        doc = asdict(self)
        for beh, out in zip(self.behaviours, doc["behaviours"], strict=True):
            for knot, kout in zip(beh.knots, out["knots"], strict=True):
                kout["status"] = knot.status
        return _plain(doc)


def _plain(value: Any) -> Any:
    """``value`` with tuples as lists, as JSON has them."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _mapping_changes(prefix: str, a: dict[str, Any], b: dict[str, Any]) -> list[Change]:
    """Entries of two mappings that differ, B's order first, then those only A has."""
    keys = [*b, *(k for k in a if k not in b)]
    return [Change(f"{prefix}.{k}", a.get(k), b.get(k)) for k in keys if a.get(k) != b.get(k)]


def _knot_pair(a: int | None, b: int | None, ka: Any, kb: Any) -> KnotChange | None:
    angles_a = ka.angles if ka is not None else {}
    angles_b = kb.angles if kb is not None else {}
    channels = [*angles_b, *(c for c in angles_a if c not in angles_b)]
    if ka is None or kb is None:
        changed = channels  # a knot only one side has: show all of it
    else:
        changed = [c for c in channels if angles_a.get(c) != angles_b.get(c)]
        if ka.t == kb.t and not changed:
            return None
    return KnotChange(a, b, (ka.t if ka is not None else None, kb.t if kb is not None else None),
                      {c: (angles_a.get(c), angles_b.get(c)) for c in changed})


def align_knots(a: list[Any], b: list[Any]) -> list[tuple[int | None, int | None]]:
    """Rows of the knots of two behaviours, aligned by time: (index in A, index in B), None
    where only the other side has the knot. Knots that replace others one for one pair up."""
    matcher = difflib.SequenceMatcher(a=[k.t for k in a], b=[k.t for k in b], autojunk=False)
    rows: list[tuple[int | None, int | None]] = []
    for _, i1, i2, j1, j2 in matcher.get_opcodes():
        for k in range(max(i2 - i1, j2 - j1)):
            rows.append((i1 + k if i1 + k < i2 else None, j1 + k if j1 + k < j2 else None))
    return rows


def diff_knots(a: list[Any], b: list[Any]) -> list[KnotChange]:
    """The knots of two behaviours that differ, in the order of :func:`align_knots`."""
    out = []
    for i, j in align_knots(a, b):
        pair = _knot_pair(i, j, a[i] if i is not None else None, b[j] if j is not None else None)
        if pair is not None:
            out.append(pair)
    return out


def _behaviour(cname: str, bname: str, a: Behaviour, b: Behaviour, ta: BehaviourTree,
               tb: BehaviourTree) -> BehaviourDiff | None:
    fields = [Change(key, getattr(a, key), getattr(b, key))
              for key in ("group", "amplitude", "timing")
              if getattr(a, key) != getattr(b, key)]
    if a.onset_time != b.onset_time:
        fields.append(Change("onset", a.onset_time, b.onset_time))
    ja, jb = ta.joint_groups.get(a.group), tb.joint_groups.get(b.group)
    joints = Change(f"joint_groups.{b.group}", ja, jb) if ja != jb else None
    knots = diff_knots(a.knots, b.knots)
    if not (fields or joints or knots):
        return None
    return BehaviourDiff(cname, bname, "changed", fields, joints, knots)


def _summary(coord: Coordinator | None) -> dict[str, Any] | None:
    """A coordinator only one side has, in brief: start (s), release, behaviour names."""
    if coord is None:
        return None
    return {"start": coord.start, "release": coord.release, "behaviours": list(coord.behaviours)}


def diff_trees(a: BehaviourTree, b: BehaviourTree) -> TreeDiff:
    """What differs from tree ``a`` to tree ``b`` (see :class:`TreeDiff`)."""
    settings = [Change(key, getattr(a, key), getattr(b, key))
                for key in ("name", "description", "end") if getattr(a, key) != getattr(b, key)]
    settings += _mapping_changes("posture", a.posture, b.posture)
    groups = _mapping_changes("joint_groups", a.joint_groups, b.joint_groups)
    coordinators: list[Change] = []
    behaviours: list[BehaviourDiff] = []
    removed: list[BehaviourDiff] = []
    for cname in [*b.coordinators, *(c for c in a.coordinators if c not in b.coordinators)]:
        ca, cb = a.coordinators.get(cname), b.coordinators.get(cname)
        path = f"coordinators.{cname}"
        if ca is None or cb is None:
            coordinators.append(Change(path, _summary(ca), _summary(cb)))
        else:
            coordinators += [Change(f"{path}.{key}", getattr(ca, key), getattr(cb, key))
                             for key in ("start", "release")
                             if getattr(ca, key) != getattr(cb, key)]
        ba = ca.behaviours if ca is not None else {}
        bb = cb.behaviours if cb is not None else {}
        for bname in bb:
            if bname not in ba:
                behaviours.append(BehaviourDiff(cname, bname, "added"))
            else:
                changed = _behaviour(cname, bname, ba[bname], bb[bname], a, b)
                if changed is not None:
                    behaviours.append(changed)
        removed += [BehaviourDiff(cname, n, "removed") for n in ba if n not in bb]
    return TreeDiff(a.name, b.name, settings, groups, coordinators, behaviours + removed)
