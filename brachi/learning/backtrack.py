"""`continuous.backtrack`: a later move not learned from where the move before's catch left
the robot is tried again from another held catch of the move before, learned again into
tolerance from where it started."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from brachi.learning.move_trials import MoveTrials
    from brachi.learning.moves import Learned, MoveSession

__all__ = ["RELEARNS", "backtracked"]

RELEARNS = 2
"""Learnings again of the move before, from its other trials, a backtrack may take to find a
held catch not taken yet."""


def backtracked(session: MoveSession, records: list[dict], done: list[Learned], move: Learned,
                first_all: dict[str, float], jacobian: np.ndarray | None) -> Learned:
    """`move` as it is, or, when it was not learned and `continuous.backtrack` allows: up to
    that many times the move before learned again into tolerance (once) and this move again
    from one of that learning's held catches (those within every tolerance first, then by
    cost). The first that learns it replaces the move before's record (`records[-1]`,
    `done[-1]`) with the learning again's; each try is a note (a safety rail)."""
    spec, k = session.spec, move.k
    tried, spent = 0, 0  # trials run that no record the ladder keeps holds
    while not move.result.success and tried < spec.continuous.backtrack and done:
        tried += 1
        again = _held_catch(session, records, done[-1], first_all, tried)
        if again is None:
            records[-1]["notes"].append(
                f"backtrack {tried}: move {k} was not learned from this move's catch; "
                f"learned again, this move gave no other held catch to start it from")
            records[-1]["rail_events"] += 1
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
            spent += move.record["n_trials"] + move.record.get("backtrack_trials", 0)
            records[-1], done[-1], move = relearned.record, relearned, retry
        else:
            records[-1]["notes"].append(note)
            records[-1]["rail_events"] += 1
            spent += retry.record["n_trials"]
    again = done[-1].relearned if done else None
    if again is not None and again.record is not records[-1]:  # learned again, not kept
        spent += again.record["n_trials"] - records[-1]["n_trials"]
    move.record["backtrack_trials"] = move.record.get("backtrack_trials", 0) + spent
    return move


def _held_catch(session: MoveSession, records: list[dict], before: Learned,
                first_all: dict[str, float], tried: int
                ) -> tuple[Learned, dict[str, float], int] | None:
    """The move before learned again under catch_and_tolerance from where it started (at
    `tried` 1: from its catch) and its least-cost held catch not taken yet (within every
    tolerance first; under `catch_and_tolerance` only those): (that learning, with a record
    of all its attempts that takes that catch; the catch's coefficients; its trial index).
    When no such catch is left, the move before is learned again (one attempt) from another
    of its trials (held ones first, then by cost), up to `RELEARNS` times: a catch learned
    into tolerance stops its learning, so learning again from the catch itself gives back
    that same catch, and the move from it the same trials. None when none is found."""
    spec = session.spec
    strict_only = spec.continuous.success == "catch_and_tolerance"
    if tried == 1:
        index = before.record["catch_trial"]
        before.taken = set() if index is None else {outcome(before.record["trials"][index])}
        before.relearned = _learn_again(session, records, before, before.trials.coefficients(
            before.result.coefficients), first_all, before.attempts, None)
    for n in range(RELEARNS + 1):
        again = before.relearned
        record = again.record
        held = sorted((t for t in record["trials"][len(before.record["trials"]):]
                       if t["held"] and outcome(t) not in before.taken
                       and (all(t["within_tolerance"].values()) or not strict_only)),
                      key=lambda t: (not all(t["within_tolerance"].values()), t["cost"]))
        if held:
            break
        origins = [] if n == RELEARNS else sorted((t for t in record["trials"]
                          if outcome(t) not in before.taken | before.origins),
                         key=lambda t: (not t["held"], t["cost"]))
        if not origins:
            return None
        origin = origins[0]
        before.origins.add(outcome(origin))
        before.relearned = _learn_again(session, records, before, dict(
            origin["coefficients"]), first_all, again.attempts, again.trials,
            f"its trial {origin['index']}, for a backtrack")
    trial = held[0]
    before.taken.add(outcome(trial))
    _take_catch(record, trial["index"], {n: trial["coefficients"][n]
                                          for n in spec.learning.coefficients})
    record["coefficients"].update({n: v for n, v in spec.continuous.initial.items()
                                   if n not in spec.learning.coefficients})
    record.update(again.trials.pace(trial["coefficients"]), success=True)
    return again, dict(trial["coefficients"]), trial["index"]


def outcome(trial: dict) -> tuple:
    """A trial's measured indices, to 1e-6: two trials alike in them are one motion (a
    timing beyond its onset's range, say, moves nothing), and so one start for the move
    after."""
    return tuple((n, round(e, 6)) for n, e in sorted(trial["error"].items()))


def _learn_again(session: MoveSession, records: list[dict], before: Learned,
                 initial: dict[str, float], first_all: dict[str, float], attempts: list,
                 kept: MoveTrials | None, origin: str | None = None) -> Learned:
    """The move before learned again under catch_and_tolerance from where it started, from
    these coefficients, its `attempts` going on (the first time with the scenario's
    attempts; from one of its trials, `origin`, with one); every held trial's start kept."""
    spec = session.spec
    continuous = {"success": "catch_and_tolerance"} | ({} if kept is None else {"attempts": 1})
    strict = spec.model_copy(update={
        "continuous": spec.continuous.model_copy(update=continuous),
        "learning": spec.learning.model_copy(update={"success": "catch_and_tolerance"})})
    again = session.learn_move(records[:-1], before.k, before.start, initial, first_all,
                               None, attempts=attempts, spec=strict, origin=origin)
    again.trials.merge(before.trials)
    if kept is not None:
        again.trials.merge(kept)
    return again


def _take_catch(record: dict, index: int, coefficients: dict[str, float]) -> None:
    """A move's record with its catch taken from its trial `index` instead."""
    trial = record["trials"][index]
    outside = [n for n, ok in trial["within_tolerance"].items() if not ok]
    record.update(coefficients=coefficients, catch_trial=index, catch_cost=trial["cost"],
                  catch_time=trial.get("catch_time"), bar_to_bar=trial.get("bar_to_bar"),
                  within_tolerance=not outside, outside_tolerance=outside)
