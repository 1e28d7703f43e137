"""The report's figure of the skill model: what it predicted for each move against what the
move then learned, and the trials each move took against its distance from what was known."""

from __future__ import annotations

from matplotlib.figure import Figure

from brachi.learning.skills import MAX_DISTANCE
from brachi.report.plotting import BAD, GOOD, NEAR, figure, grid
from brachi.report.run import Run

__all__ = ["predicted_moves", "skills"]


def predicted_moves(run: Run) -> list[dict]:
    """The moves (move 0 first) whose start the skills predicted: move, prediction, learned
    coefficients, trials, verdict colour."""
    result = run.result
    out = []
    if result.get("prediction"):
        out.append({"move": 0, "prediction": result["prediction"],
                    "coefficients": result["coefficients"], "trials": result["n_trials"],
                    "colour": GOOD if result["success"] else BAD})
    for m in result.get("moves") or ():
        if m.get("prediction"):
            out.append({"move": m["move"], "prediction": m["prediction"],
                        "coefficients": m["coefficients"], "trials": m["n_trials"],
                        "colour": BAD if not m["success"] else GOOD if m["within_tolerance"]
                        else NEAR})
    return out


def skills(run: Run) -> Figure:
    """Left: each coefficient the skills predicted at a move's start (x) against the one the
    move learned (y), a marker per coefficient and move; on the diagonal the prediction
    needed no change. Right: the trials each move took against the distance from its
    situation to the nearest skill known when it started (in the features' scales; dotted:
    the distance beyond which a prediction is flagged), green learned, orange held outside
    tolerance, red not learned."""
    moves = predicted_moves(run)
    fig = figure(11, 4.2)
    left, right = grid(fig, 2, ncols=2)
    names = sorted({n for m in moves for n in m["prediction"]["coefficients"]})
    low = high = None
    for name in names:
        xs = [m["prediction"]["coefficients"][name] for m in moves
              if name in m["prediction"]["coefficients"]]
        ys = [m["coefficients"][name] for m in moves if name in m["prediction"]["coefficients"]]
        left.plot(xs, ys, "o", ms=4, label=name)
        low = min([*xs, *ys, *([low] if low is not None else [])])
        high = max([*xs, *ys, *([high] if high is not None else [])])
    if low is not None:
        left.plot([low, high], [low, high], color="#555555", lw=0.8, ls="--")
    left.set(xlabel="predicted", ylabel="learned", title="coefficients: predicted and learned")
    left.legend(fontsize=7, ncols=2)
    right.scatter([m["prediction"]["distance"] for m in moves], [m["trials"] for m in moves],
                  c=[m["colour"] for m in moves], edgecolors="k", linewidths=0.4)
    for m in moves:
        right.annotate(str(m["move"]), (m["prediction"]["distance"], m["trials"]),
                       fontsize=6, xytext=(3, 2), textcoords="offset points")
    right.axvline(MAX_DISTANCE, color="#555555", lw=0.8, ls=":")
    right.set(xlabel="distance to the nearest skill (feature scales)", ylabel="trials",
              title="trials against what was known")
    right.set_xlim(left=0)
    right.set_ylim(0, max([m["trials"] for m in moves], default=1) + 1)
    return fig
