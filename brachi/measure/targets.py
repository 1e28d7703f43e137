"""The targets p* of a move, resolved for its geometry (gap, rise) into plain numbers.

A scenario's `targets:` (the first move's) and `continuous.targets:` (the later moves') give,
per index, a table of p* - target over nodes of gap and rise (`TargetsSpec`). A move's
targets are each index's `target` plus its table read at the move's geometry: bilinear
between the nodes, and outside them at the nearest geometry the nodes cover. `at_geometry`
returns the scenario with every index's `target` so set and its `targets` cleared: the
learners, `brachi.measure.indices` (errors, cost, within_tolerance) and the result records
see plain numbers, and resolving such a scenario again changes nothing.

Who resolves: `TrialRunner` (a trial's errors and cost are those of its ladder's first move)
and `brachi.learning.session.learn` for the first move (`first_move`);
`brachi.learning.moves.learn_moves` for each later move (`at_geometry`), from its own gap and
rise. Units: m (gap, rise), and the indices' own (m or rad). numpy only.
"""

from __future__ import annotations

import numpy as np

from brachi.config.models import LadderSpec, Scenario, TargetsSpec

__all__ = ["at_geometry", "change_at", "first_move", "geometry", "resolved"]


def _bracket(nodes: list[float], value: float) -> tuple[int, int, float]:
    """The nodes around `value` (held to the nodes' range) and the weight of the upper one."""
    if len(nodes) == 1 or value <= nodes[0]:
        return 0, 0, 0.0
    if value >= nodes[-1]:
        last = len(nodes) - 1
        return last, last, 0.0
    hi = int(np.searchsorted(nodes, value, side="right"))
    lo = hi - 1
    return lo, hi, (value - nodes[lo]) / (nodes[hi] - nodes[lo])


def change_at(spec: TargetsSpec, name: str, gap: float, rise: float) -> float:
    """p* - target of index `name` at (gap, rise), m: its table read bilinearly, the geometry
    held to the nodes' range; 0 for an index with no table."""
    rows = spec.change.get(name)
    if rows is None:
        return 0.0
    i0, i1, u = _bracket(spec.gaps, gap)
    j0, j1, w = _bracket(spec.rises, rise)
    low = (1 - w) * rows[i0][j0] + w * rows[i0][j1]
    high = (1 - w) * rows[i1][j0] + w * rows[i1][j1]
    return float((1 - u) * low + u * high)


def geometry(ladder: LadderSpec, from_bar: int, to_bar: int) -> tuple[float, float]:
    """(gap, rise) of the move from bar `from_bar` to bar `to_bar`, m (to the nm, as
    `LadderSpec.gap`)."""
    (y0, z0), (y1, z1) = ladder.axes[from_bar], ladder.axes[to_bar]
    return round(y1 - y0, 9), round(z1 - z0, 9)


def at_geometry(scenario: Scenario, gap: float, rise: float) -> Scenario:
    """The scenario with each index's target resolved for a move of this gap and rise (m)
    from its `targets` (see the module's doc), and `targets` cleared; the scenario itself
    when it has none."""
    spec = scenario.targets
    if spec is None:
        return scenario
    specs = {name: index.model_copy(update={
        "target": float(index.target + change_at(spec, name, gap, rise))})
        for name, index in scenario.indices.items()}
    return scenario.model_copy(update={"indices": specs, "targets": None})


def first_move(scenario: Scenario) -> Scenario:
    """The scenario with the targets of its first move: from `ladder.start` to
    `ladder.target`."""
    if scenario.targets is None:
        return scenario
    ladder = scenario.ladder
    return at_geometry(scenario, *geometry(ladder, ladder.start, ladder.target))


def resolved(scenario: Scenario) -> dict[str, float]:
    """Index name -> target of a resolved scenario (ValueError if it still has a table)."""
    if scenario.targets is not None:
        raise ValueError("the scenario's targets are not resolved for a move yet")
    return {name: float(index.target) for name, index in scenario.indices.items()}
