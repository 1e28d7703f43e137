"""The envelope of ladders a scenario learns: the first move over a grid of (gap, rise) from
rest, and random ladders learned in place, every move.

A grid cell is one learn run of the first move alone, on a two-bar ladder (bar 0 at y = 0
and the scenario's start height, bar 1 `gap` further and `rise` up), with its own seed
(`run_grid_cell`, a pure function of the study and the cell, so any pool gives the same
rows). Its row says whether it learned (the scenario's success rule: for the shipped ones a
held catch with every index within its tolerance), in how many trials, and how often the
safety rails acted (`rails`: the learner's recoveries, each a note). A random ladder
(`brachi.config.random_ladder`) is learned by the jobs layer (`brachi.jobs.envelope`);
`ladder_row` turns its run's result.json and replay.json into a row. `envelope_map` draws
both over (gap, rise). Lengths in m.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from brachi.config import load_scenario
from brachi.config.ladder import LadderSpec
from brachi.config.random_ladder import ladder_yaml, random_ladder
from brachi.learning.session import learn
from brachi.learning.verdicts import move_verdict
from brachi.runs import write_atomic
from brachi.runs.records import trials_run

__all__ = ["GRID_GAPS", "GRID_RISES", "EnvelopeSpec", "GridCell", "envelope_map",
           "grid_cells", "grid_summary", "ladder_row", "ladders_summary", "learned",
           "run_grid_cell", "two_bars"]

GRID_GAPS = (0.30, 0.34, 0.38, 0.42, 0.46, 0.50)  # m
GRID_RISES = (-0.08, -0.04, 0.0, 0.04, 0.08)  # m


@dataclass(frozen=True)
class EnvelopeSpec:
    """A study: the scenario (a file or a shipped name) and its --set overrides; the grid
    (gaps x rises x seeds, empty gaps: no grid) with its tracker noise (m; None: the
    scenario's); `ladders` random ladders of `bars` bars (seeds `seed` .. `seed + ladders -
    1`, gaps in `ladder_gaps`, each rise within +-`rise`, every bar within +-`band` of bar
    0); the learner (None: the scenario's)."""

    scenario: str
    overrides: tuple[str, ...] = ()
    gaps: tuple[float, ...] = GRID_GAPS
    rises: tuple[float, ...] = GRID_RISES
    seeds: int = 1
    noise: float | None = None
    ladders: int = 0
    bars: int = 12
    ladder_gaps: tuple[float, float] = (0.30, 0.50)
    rise: float = 0.08
    band: float = 0.08
    seed: int = 0
    learner: str | None = None

    def ladder(self, index: int) -> tuple[int, LadderSpec]:
        """The seed and the ladder of random ladder `index`."""
        seed = self.seed + index
        return seed, random_ladder(seed, self.bars, self.ladder_gaps, self.rise, self.band)

    def ladder_text(self, index: int) -> str:
        seed, ladder = self.ladder(index)
        return ladder_yaml(ladder, f"brachi ladder random --seed {seed} --bars {self.bars} "
                           f"--gaps {self.ladder_gaps[0]:g}:{self.ladder_gaps[1]:g} --rise "
                           f"{self.rise:g} --band {self.band:g}")


@dataclass(frozen=True)
class GridCell:
    gap: float
    rise: float
    seed: int

    @property
    def id(self) -> str:
        return f"gap{self.gap:.3f}_rise{self.rise:+.3f}_seed{self.seed}"


def grid_cells(spec: EnvelopeSpec) -> list[GridCell]:
    """Every (gap, rise, seed) of the grid, seeds `spec.seed` .. `spec.seed + seeds - 1`."""
    return [GridCell(g, r, spec.seed + s) for g in spec.gaps for r in spec.rises
            for s in range(spec.seeds)]


def two_bars(gap: float, rise: float, height: float) -> str:
    """The ladder file of a first move: bar 0 at (0, height), bar 1 at (gap, height + rise)."""
    return ("ladder:\n  bars:\n"
            f"    - {{y: 0.0, z: {height:.4f}}}\n"
            f"    - {{y: {gap:.4f}, z: {height + rise:.4f}}}\n"
            "  start: 0\n  target: 1\n")


def _overrides(spec: EnvelopeSpec, seed: int) -> list[str]:
    return [*spec.overrides, f"seed={seed}",
            *([f"tracker.noise={spec.noise:g}"] if spec.noise is not None else []),
            *([f"learning.learner={spec.learner}"] if spec.learner else [])]


def run_grid_cell(spec: EnvelopeSpec, cell: GridCell, folder: Path) -> dict:
    """One grid cell's learn run of the first move (its ladder file written in `folder`, so
    `brachi learn SCENARIO --ladder FILE` runs the cell again); the row envelope.json
    keeps."""
    base, _ = load_scenario(spec.scenario, spec.overrides)
    height = base.ladder.axes[base.ladder.start][1]
    path = folder / f"{cell.id}.yaml"
    write_atomic(path, two_bars(cell.gap, cell.rise, height))
    scenario, tree = load_scenario(spec.scenario, _overrides(spec, cell.seed), ladder=path)
    scenario = scenario.model_copy(update={"continuous": scenario.continuous.model_copy(
        update={"moves": 1})})
    result = learn(scenario, tree, None)
    held = [t for t in result.trials if t.get("held")]
    costs = [t["cost"] for t in result.trials if t["role"] == "current"]
    return {"cell": cell.id, "gap": cell.gap, "rise": cell.rise, "seed": cell.seed,
            "success": learned(result.success, result.trials, result.first_success),
            "trials": result.n_trials, "steps": result.steps,
            "held_trials": len(held), "rails": len(result.notes),
            "first_cost": costs[0] if costs else None,
            "last_cost": costs[-1] if costs else None, "message": result.message,
            "ladder_file": path.name, "wall_s": round(result.wall_time, 3)}


def learned(success: bool, trials: Sequence[dict], first_success: int | None) -> bool:
    """A first move learned: its run met its success rule with a held catch every index of
    which is within its tolerance (whatever the rule asks)."""
    if not success or first_success is None:
        return False
    won = trials[first_success]
    return bool(won.get("held")) and all(won["within_tolerance"].values())


def ladder_row(seed: int, ladder: LadderSpec, result: dict | None,
               replay: dict | None) -> dict:
    """A random ladder's row from its learn run's result.json (`result`, None when the run
    stopped before it wrote one) and its replay's replay.json (`replay`, None when not
    replayed): every move's gap, rise, whether it was learned, its trials and rails; whether
    the replay crossed without a fall."""
    moves = [] if result is None else [{"move": 0, "gap": ladder.gap(ladder.start + 1),
              "rise": ladder.rise(ladder.start + 1),
              "learned": learned(result["success"], result["trials"],
                                 result["first_success"]),
              "trials": result["n_trials"], "rails": len(result.get("notes", []))}]
    for m in (result or {}).get("moves", []):
        moves.append({"move": m["move"], "gap": m["gap"], "rise": m["rise"],
                      "learned": move_verdict(m) == "learned",
                      "trials": trials_run(m), "rails": m["rail_events"]})
    wanted = ladder.count - 1 - ladder.start
    crossed = replay is not None and replay["moves_completed"] == wanted and not replay["fell"]
    return {"ladder": seed, "bars": ladder.count, "moves": moves,
            "learned": len(moves) == wanted and all(m["learned"] for m in moves),
            "replay_moves": None if replay is None else replay["moves_completed"],
            "fell": None if replay is None else bool(replay["fell"]), "crossed": crossed}


def _spread(values: Sequence[float]) -> dict | None:
    if not values:
        return None
    return {"median": statistics.median(values), "worst": max(values),
            "mean": round(statistics.fmean(values), 3)}


def grid_summary(rows: Sequence[dict]) -> dict:
    """Cells learned (of the runs, and of the (gap, rise) cells every seed learned), trials
    of the learned runs (median, worst), rails summed and the runs where any acted."""
    ok = [r for r in rows if r["success"]]
    by_cell: dict[tuple, list[bool]] = {}
    for r in rows:
        by_cell.setdefault((r["gap"], r["rise"]), []).append(r["success"])
    return {"runs": len(rows), "learned": len(ok),
            "cells": len(by_cell), "cells_learned_every_seed": sum(all(v) for v in
                                                                  by_cell.values()),
            "trials": _spread([r["trials"] for r in ok]),
            "rails": sum(r["rails"] for r in rows),
            "runs_with_rails": sum(r["rails"] > 0 for r in rows)}


def ladders_summary(rows: Sequence[dict]) -> dict:
    """Ladders with every move learned, ladders crossed by the replay, moves learned, trials
    a learned move (median, worst), rails summed, ladders stopped by an error; and by move
    index along the ladder (`by_move`: the moves tried there, learned, their trials), where a
    state that drifts from move to move shows."""
    moves = [m for r in rows for m in r["moves"]]
    at: dict[int, list[dict]] = {}
    for m in moves:
        at.setdefault(m["move"], []).append(m)
    return {"ladders": len(rows), "learned": sum(r["learned"] for r in rows),
            "crossed": sum(r["crossed"] for r in rows),
            "moves": len(moves), "moves_learned": sum(m["learned"] for m in moves),
            "trials": _spread([m["trials"] for m in moves if m["learned"]]),
            "rails": sum(m["rails"] for m in moves),
            "errors": sum("error" in r for r in rows),
            "by_move": [{"move": k, "moves": len(at[k]),
                         "learned": sum(m["learned"] for m in at[k]),
                         "trials": _spread([m["trials"] for m in at[k] if m["learned"]])}
                        for k in sorted(at)]}


def envelope_map(spec: EnvelopeSpec, grid: Sequence[dict], ladders: Sequence[dict],
                 path: Path) -> None:
    """envelope.png: the grid's success rate and median trials per (gap, rise) cell, with
    the rails that acted (r N), and the random ladders' moves at their (gap, rise): learned
    (o) or not (x), coloured by trials."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (2 if grid else 0) + (1 if ladders else 0)
    fig, axes = plt.subplots(1, max(panels, 1), figsize=(5.2 * max(panels, 1), 4.4),
                             constrained_layout=True, squeeze=False)
    axes = list(axes[0])
    if grid:
        _grid_panels(spec, grid, axes[0], axes[1], fig)
    if ladders:
        ax = axes[-1]
        moves = [m for r in ladders for m in r["moves"]]
        art = None
        for learned, marker in ((True, "o"), (False, "x")):
            sel = [m for m in moves if m["learned"] == learned]
            if sel:
                art = ax.scatter([m["gap"] for m in sel], [m["rise"] for m in sel],
                                 c=[m["trials"] for m in sel], cmap="viridis_r", marker=marker,
                                 vmin=1, vmax=max(m["trials"] for m in moves),
                                 label="learned" if learned else "not learned")
        if art is not None:  # none when every ladder stopped before its first move
            fig.colorbar(art, ax=ax, label="trials")
            ax.legend(loc="upper center", fontsize=8, ncols=2)
        (low, high), rise = spec.ladder_gaps, max(spec.rise, 0.01)
        ax.set_xlim(low - 0.02, high + 0.02)
        ax.set_ylim(-1.25 * rise, 1.25 * rise)
        ax.grid(alpha=0.3)
        ax.set_xlabel("gap (m)")
        ax.set_ylabel("rise (m)")
        s = ladders_summary(ladders)
        ax.set_title(f"{s['ladders']} random ladders: {s['moves_learned']}/{s['moves']} moves "
                     f"learned, {s['crossed']} crossed")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _grid_panels(spec: EnvelopeSpec, grid: Sequence[dict], a, b, fig) -> None:
    gaps, rises = list(spec.gaps), list(spec.rises)
    rate = np.full((len(rises), len(gaps)), math.nan)
    med = np.full_like(rate, math.nan)
    rails = np.zeros_like(rate)
    for i, rise in enumerate(rises):
        for j, gap in enumerate(gaps):
            sel = [r for r in grid if r["gap"] == gap and r["rise"] == rise]
            if sel:
                rate[i, j] = np.mean([r["success"] for r in sel])
                ok = [r["trials"] for r in sel if r["success"]]
                med[i, j] = np.median(ok) if ok else math.nan
                rails[i, j] = sum(r["rails"] for r in sel)
    for ax, data, title, cmap in ((a, rate, "learned (rate over seeds)", "RdYlGn"),
                                  (b, med, "median trials when learned", "viridis_r")):
        im = ax.imshow(data, origin="lower", cmap=cmap, aspect="auto",
                       vmin=0 if ax is a else None, vmax=1 if ax is a else None)
        ax.set_xticks(range(len(gaps)), [f"{g:.2f}" for g in gaps])
        ax.set_yticks(range(len(rises)), [f"{r:+.2f}" for r in rises])
        ax.set_xlabel("gap (m)")
        ax.set_ylabel("rise (m)")
        ax.set_title(f"first move: {title}")
        for i in range(len(rises)):
            for j in range(len(gaps)):
                if np.isfinite(data[i, j]):
                    text = f"{data[i, j]:.2g}" + (f"\nr {int(rails[i, j])}" if rails[i, j]
                                                   else "")
                    ax.text(j, i, text, ha="center", va="center", fontsize=8)
        fig.colorbar(im, ax=ax)
