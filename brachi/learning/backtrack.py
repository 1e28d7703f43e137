"""`continuous.backtrack`: a later move not learned from where the move before's catch left
the robot is tried again from another held catch of the move before, learned again into
tolerance from where it started."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from brachi.learning.moves import Learned, MoveSession

__all__ = ["backtracked"]


def backtracked(session: MoveSession, records: list[dict], done: list[Learned], move: Learned,
                first_all: dict[str, float], jacobian: np.ndarray | None) -> Learned:
    """`move` as it is, or, when it was not learned and `continuous.backtrack` allows: up to
    that many times the move before learned again into tolerance (once) and this move again
    from one of that learning's held catches (those within every tolerance first, then by
    cost). The first that learns it replaces the move before's record (`records[-1]`,
    `done[-1]`) with the learning again's; each try is a note (a safety rail)."""
    spec, k = session.spec, move.k
    tried = 0
    while not move.result.success and tried < spec.continuous.backtrack and done:
        tried += 1
        again = _held_catch(session, records, done[-1], first_all, tried)
        if again is None:
            break
        relearned, coefficients, index = again
        retry = session.learn_move(records[:-1] + [relearned.record], k,
                                   relearned.trials.start_after(coefficients), coefficients,
                                   first_all, jacobian)
        note = (f"backtrack {tried}: move {k} was not learned from this move's catch "
                f"(trial {records[-1]['catch_trial']}); from its trial {index} of "
                f"{relearned.record['n_trials']} (learned again into tolerance from its "
                f"start): {'learned' if retry.result.success else 'not learned either'}")
        if retry.result.success:
            relearned.record["notes"] = [*records[-1]["notes"], note]
            relearned.record["rail_events"] = len(relearned.record["notes"])
            records[-1], done[-1], move = relearned.record, relearned, retry
        else:
            records[-1]["notes"].append(note)
            records[-1]["rail_events"] += 1
    return move


def _held_catch(session: MoveSession, records: list[dict], before: Learned,
                first_all: dict[str, float], tried: int
                ) -> tuple[Learned, dict[str, float], int] | None:
    """The move before learned again under catch_and_tolerance from where it started (once:
    at `tried` 1), and the `tried`-th of that learning's held catches: (that learning, with a
    record of all its attempts that takes that catch; the catch's coefficients; its trial
    index); None when there is no such catch."""
    spec = session.spec
    if tried == 1:
        strict = spec.model_copy(update={
            "continuous": spec.continuous.model_copy(update={"success": "catch_and_tolerance"}),
            "learning": spec.learning.model_copy(update={"success": "catch_and_tolerance"})})
        caught = before.trials.coefficients(before.result.coefficients)
        again = session.learn_move(records[:-1], before.k, before.start, caught, first_all,
                                   None, attempts=before.attempts, spec=strict)
        again.trials.merge(before.trials)
        before.relearned = again
    again = before.relearned
    if again is None:
        return None
    record = again.record
    held = sorted((t for t in record["trials"][len(before.record["trials"]):] if t["held"]),
                  key=lambda t: (not all(t["within_tolerance"].values()), t["cost"]))
    if tried > len(held):
        return None
    trial = held[tried - 1]
    _take_catch(record, trial["index"], {n: trial["coefficients"][n]
                                          for n in spec.learning.coefficients})
    record["coefficients"].update({n: v for n, v in spec.continuous.initial.items()
                                   if n not in spec.learning.coefficients})
    record.update(again.trials.pace(trial["coefficients"]), success=True)
    return again, dict(trial["coefficients"]), trial["index"]


def _take_catch(record: dict, index: int, coefficients: dict[str, float]) -> None:
    """A move's record with its catch taken from its trial `index` instead."""
    trial = record["trials"][index]
    outside = [n for n, ok in trial["within_tolerance"].items() if not ok]
    record.update(coefficients=coefficients, catch_trial=index, catch_cost=trial["cost"],
                  catch_time=trial.get("catch_time"), bar_to_bar=trial.get("bar_to_bar"),
                  within_tolerance=not outside, outside_tolerance=outside)
