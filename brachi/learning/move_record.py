"""A later move's record (`brachi.runs.records.MoveRecord`) from its attempts' learning:
the one place `brachi.learning.moves` builds the dict it writes to moves.jsonl."""

from __future__ import annotations

from brachi.engine.continuous import MoveStart
from brachi.learning.session import LearnResult
from brachi.runs.records import MoveRecord, fields_of

__all__ = ["SIDE", "move_record"]

SIDE = {"l": "left", "r": "right"}  # a MoveStart's free hand, as a record names it


def move_record(k: int, start: MoveStart, bar: int, gap: float, rise: float,
                 attempts: list[tuple[int, str, LearnResult]], situation: dict | None = None,
                 targets: dict[str, float] | None = None) -> dict:
    """A later move's record: its targets p* (resolved for its gap and rise), its attempts'
    trials in one list (indices running on), their notes, and a note for each attempt after
    the first (a safety rail); `situation`: where it started, as measured
    (`brachi.engine.situation`), None when not kept."""
    trials: list[dict] = []
    notes: list[str] = []
    for n, (origin, why, result) in enumerate(attempts, start=1):
        if n > 1:
            notes.append(f"attempt {n}: from move {origin}'s coefficients ({why}), a fresh "
                         f"W, after attempt {n - 1} ended: {attempts[n - 2][2].message}")
        notes.extend(f"attempt {n}: {line}" if len(attempts) > 1 else line
                     for line in result.notes)
        base = len(trials)
        trials.extend({**t, "index": base + i, "attempt": n}
                      for i, t in enumerate(result.trials))
    origin, why, result = attempts[-1]
    last = trials[-1] if trials else {}
    won = (trials[len(trials) - len(result.trials) + result.first_success]
           if result.success and result.first_success is not None else None)
    outside = [] if won is None else [n for n, ok in won["within_tolerance"].items() if not ok]
    return fields_of(MoveRecord, {
        "move": k, "from_bar": bar, "to_bar": bar + 1, "free_hand": SIDE[start.free_hand],
        "gap": gap, "rise": rise, "targets": targets, "success": result.success,
        "message": result.message,
        "start_from": origin, "start_why": why, "attempts": len(attempts),
        "reused": bool(result.success and len(trials) == 1),
        "learner": result.learner, "steps": sum(a[2].steps for a in attempts),
        "n_trials": len(trials), "coefficients": result.coefficients,
        "cost": [t["cost"] for t in trials if t["role"] == "current"],
        "catch_time": last.get("catch_time"), "bar_to_bar": last.get("bar_to_bar"),
        "catch_trial": None if won is None else won["index"],
        "catch_cost": None if won is None else won["cost"],
        "within_tolerance": won is not None and not outside, "outside_tolerance": outside,
        "notes": notes, "rail_events": len(notes), "trials": trials, "situation": situation,
    })
