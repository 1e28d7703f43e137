"""The report's figures of the moves learned one after another: trials and coefficients per
move, and the pace and energy along the ladder."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from brachi.report.plotting import BAD, FINAL, GOOD, NEAR, figure, grid
from brachi.report.run import Run
from brachi.runs.records import trials_run

__all__ = ["moves", "pace", "pace_totals"]


def moves(run: Run) -> Figure:
    """Top left: trials each move took to a held catch (move 0 as the paper's rule learned
    it; a later move starts from an earlier move's coefficients: one trial when they catch at
    once), orange when that catch had an index outside its tolerance. The other panels:
    each coefficient learned for the later moves against the gap to the bar caught (m),
    coloured by the rise (m; a drop is negative), circles left-handed moves, triangles
    right-handed."""
    records = run.result["moves"]
    names = list(records[0]["coefficients"]) if records else []
    fig = figure(11, 3.0 * math.ceil((len(names) + 1) / 3))
    axes = grid(fig, len(names) + 1)
    trials = [run.result["n_trials"], *(trials_run(m) for m in records)]
    colours = [GOOD, *(BAD if not m["success"] else NEAR if m.get("within_tolerance") is False
                       else GOOD for m in records)]
    axes[0].bar(range(len(trials)), trials, color=colours)
    axes[0].set(xlabel="move", ylabel="trials", title="trials per move")
    axes[0].legend(handles=[Patch(color=c, label=t) for c, t in (
        (GOOD, "learned"), (NEAR, "held outside tolerance"), (BAD, "not learned"))
        if c in colours], fontsize=7)
    rises = np.array([m["rise"] for m in records], float)
    span = max(0.01, float(np.max(np.abs(rises)))) if rises.size else 0.01
    for ax, name in zip(axes[1:], names, strict=True):
        for hand, marker in (("left", "o"), ("right", "^")):
            mine = [m for m in records if m["free_hand"] == hand and m["success"]]
            if mine:
                points = ax.scatter([m["gap"] for m in mine],
                                    [m["coefficients"][name] for m in mine],
                                    c=[m["rise"] for m in mine], cmap="coolwarm",
                                    vmin=-span, vmax=span, marker=marker,
                                    edgecolors="k", linewidths=0.4)
        gaps = [m["gap"] for m in records]
        ax.set_xlim(min(gaps) - 0.03, max(gaps) + 0.03)
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.set(xlabel="gap (m)", ylabel=name, title=f"{name} per move")
    if names and any(m["success"] for m in records):
        fig.colorbar(points, ax=axes[1:], label="rise (m)", shrink=0.8)
    return fig


def pace_totals(records: list[dict]) -> dict | None:
    """Over the later moves learned or held (`success`) with a measured pace: moves, time
    (s, the catch-to-catch times summed), distance (m along the ladder), speed (m/s),
    positive work (J), cost of transport (J/(kg m)) and the catch-to-catch median, min and
    max (s); None when there is none."""
    done = [m for m in records if m.get("success") and m.get("catch_to_catch") is not None]
    if not done:
        return None
    times = [m["catch_to_catch"] for m in done]
    distance = sum(m["gap"] for m in done)
    work = sum(m["positive_work"] for m in done)
    # a move's work over its cost of transport is the robot's mass times its distance
    mass_distance = sum(m["positive_work"] / m["cost_of_transport"] for m in done)
    return {"moves": len(done), "time": sum(times), "distance": distance,
            "speed": distance / sum(times), "positive_work": work,
            "cost_of_transport": work / mass_distance, "median": float(np.median(times)),
            "min": min(times), "max": max(times)}


def pace(run: Run) -> Figure:
    """Along the ladder, each later move (by the bar it caught; circles left-handed moves,
    triangles right-handed): the time from the catch before to its own (s), its speed along
    the ladder over that time (m/s), the servos' positive mechanical work over it (J: at each
    step the positive part of each servo's torque on its joint, the actuator force less the
    joint's damping (back-EMF and gear friction) times its speed, times that speed) and its
    cost of transport (that work per kg of robot per m along the ladder). Dashed: the mean
    over the moves (time and work summed, then divided)."""
    records = [m for m in run.result["moves"] if m.get("success")
               and m.get("catch_to_catch") is not None]
    totals = pace_totals(records) or {}
    fig = figure(11, 6.0)
    axes = grid(fig, 4, ncols=2)
    panels = (("catch_to_catch", "catch to catch (s)", totals.get("time", 0) / max(1, len(
                  records))),
              ("speed", "speed along the ladder (m/s)", totals.get("speed")),
              ("positive_work", "positive work (J)", totals.get("positive_work", 0) / max(
                  1, len(records))),
              ("cost_of_transport", "cost of transport (J/(kg m))",
               totals.get("cost_of_transport")))
    for ax, (key, label, mean) in zip(axes, panels, strict=True):
        for hand, marker in (("left", "o"), ("right", "^")):
            mine = [m for m in records if m["free_hand"] == hand]
            ax.plot([m["to_bar"] for m in mine], [m[key] for m in mine], marker, ms=6,
                    color=GOOD if hand == "left" else FINAL, ls="", label=f"{hand} hand")
        if mean is not None and records:
            ax.axhline(mean, color="#555555", lw=0.8, ls="--")
        ax.set(xlabel="bar caught", ylabel=label, title=label)
        ax.set_ylim(bottom=0)
    axes[0].legend(fontsize=7)
    return fig
