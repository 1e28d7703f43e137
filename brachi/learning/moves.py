"""Learning a ladder's moves one after another, each from where the one before left the robot.

`brachi learn` on a scenario with `continuous.moves` > 1 learns move 0 (bar start to
start + 1, from rest) as any scenario's first move. Then for k = 1, 2, ...: move k's trials all
start from the simulator state that move k - 1's learned trial reached when its rear hand let
go (`brachi.engine.continuous.MoveStart`: swinging from the bar just caught), or in the swing
gait (`continuous.gait: swing`) when its catch was sensed: there move k's trials learn its
release too. A trial runs the
secondary swing and locomotion with the arms' roles swapped, to bar k + 1, and ends
`trial.hold` after its own rear hand let go. Its performance is the move's indices in the
first move's frame (a right-handed move is measured on the mirrored markers, x-signed indices
flipped back), so one p* serves every move.

Move k starts from the coefficients of the last learned move with the same hand, gap and
rise (within `SAME_GEOMETRY`: "reused" when they catch at once), else from move k - 1's; a
learner that keeps a Jacobian (jacobian) starts from the last move's W instead of measuring
one, and `damped` probes only the directions that W responds to (`brachi.learning.affine`)
except in a move that starts from a learned move of the same hand, gap and rise (measured:
on long.yaml's uniform ladder the full simplex there cost fewer trials). A move's learning
ends at its first trial, probe or not, that meets `continuous.success`: a held catch (the
robot caught bar k + 1 and hung on), with `catch_and_tolerance` every index within its
tolerance too; that trial's coefficients are the move's. Under `catch` (the default) such a
move may hold its catch outside an index's tolerance: its record says so
(`within_tolerance`, `outside_tolerance`), and it is counted and reported as caught and
held, not as learned (`MovesResult.outcome`). A move that meets no success within its budget is
learned again from the next start `_starts` offers, with a fresh W, up to
`continuous.attempts` times (each retry a safety rail: a note); an attempt that ended with
held catches outside tolerance (`continuous.success: catch_and_tolerance`) is first followed
by one from its own best held catch (`best_held`); learning stops at the first
move still not learned. Because every trial of move k starts from the exact state of move
k - 1's learned trial, `brachi replay` from rest reproduces the learned moves, catch for
catch.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.continuous import ContinuousRunner, MoveStart
from brachi.engine.mirror import mirror_flips
from brachi.engine.trial import TrialResult
from brachi.learning.session import LearnResult, OnTrial, default_budget, learn
from brachi.measure import indices
from brachi.runs.records import move_verdict

__all__ = ["MoveTrials", "MovesResult", "carried", "learn_moves", "move_scenario",
           "SAME_GEOMETRY"]

PACE = ("catch_to_catch", "speed", "positive_work", "cost_of_transport", "peak_joint_speed")
SAME_GEOMETRY = 1e-3  # m: moves whose gap and rise differ less are the same move
SAME = "the same hand, gap and rise"  # why a move starts from a learned move's coefficients
SIDE = {"l": "left", "r": "right"}
HELD = "best held catch, outside tolerance"  # why a retry starts from an attempt's own trial


class MoveTrials:
    """Trials of one move from its `MoveStart`, shaped like `TrialRunner` for `learn`."""

    def __init__(self, runner: ContinuousRunner, start: MoveStart,
                 initial: dict[str, float]) -> None:
        self.runner, self.start, self.initial = runner, start, dict(initial)
        specs = runner.scenario.indices
        self.specs = dict(specs)
        self.flip = {n: mirror_flips(s) for n, s in specs.items()}
        self.after: dict[tuple, MoveStart] = {}  # coefficients -> where the next move starts
        self.paces: dict[tuple, dict] = {}  # coefficients -> the held move's pace and energy

    def coefficients(self, values: dict[str, float] | None = None) -> dict[str, float]:
        return self.runner.coefficients(self.initial, values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        coeffs = self.coefficients(values)
        result = self.runner.run_moves(1, plan=[coeffs], start=self.start, seed=seed)
        move = result.moves[0]
        sign = -1.0 if move.free_hand != self.runner.free else 1.0
        perf = {n: move.performance.get(n, math.nan) * (sign if self.flip[n] else 1.0)
                for n in self.specs}
        held = bool(move.caught and not result.fell and result.failure is None
                    and result.stop_reason.endswith("moves done"))
        if held:
            self.after[_key(coeffs)] = result.starts[-1]
            self.paces[_key(coeffs)] = {n: getattr(move, n) for n in PACE}
        return TrialResult(
            coefficients=coeffs, caught=move.caught, held=held, catch_time=move.catch_time,
            release_time=move.locomotion_time, bar_to_bar=move.bar_to_bar,
            performance=perf, errors=indices.errors(self.specs, perf),
            within_tolerance=indices.within_tolerance(self.specs, perf),
            cost=indices.cost(self.specs, perf), peak_torque={},
            closest_approach=move.closest_approach, approach_speed=move.approach_speed,
            catch_work=move.catch_work, catch_peak_force=move.catch_peak_force,
            failure=result.failure or (result.stop_reason if result.fell else None),
            warnings=list(result.warnings))

    def start_after(self, coefficients: dict[str, float]) -> MoveStart | None:
        """Where the next move starts after the held trial with these coefficients."""
        return self.after.get(_key(self.coefficients(coefficients)))


def pace_of(held: dict[tuple, dict], coefficients: dict[str, float]) -> dict:
    """A held trial's pace and energy (`PACE`: catch-to-catch time, s; speed along the
    ladder, m/s; the servos' positive work, J; cost of transport, J/(kg m); each joint's
    largest speed, rad/s) from `MoveTrials.paces`, by its full coefficients."""
    return dict(held.get(_key(coefficients), dict.fromkeys(PACE)))


def _key(coeffs: dict[str, float]) -> tuple:
    return tuple(sorted(coeffs.items()))


def move_scenario(scenario: Scenario) -> Scenario:
    """The scenario as a later move's learning sees it: `continuous`'s learner, coefficients,
    steps and success rule in place of `learning`'s, and `continuous.indices` (when given) in
    place of `indices`."""
    spec, learning = scenario.continuous, scenario.learning
    later = {n: scenario.indices[n] if s == "same" else s for n, s in spec.indices.items()}
    return scenario.model_copy(update={"indices": later or scenario.indices,
                                       "learning": learning.model_copy(update={
        "learner": spec.learner or learning.learner,
        "coefficients": list(spec.coefficients or learning.coefficients),
        "max_steps": spec.max_steps or learning.max_steps,
        "max_change": spec.max_change or learning.max_change,
        "success": spec.success})})


@dataclass
class MovesResult:
    """The moves after the first: one record each (see `learn_moves`), and why it stopped."""

    moves: list[dict] = field(default_factory=list)
    message: str = ""

    @property
    def caught(self) -> int:
        """Moves that met their success rule: a held catch (`continuous.success`)."""
        return sum(1 for m in self.moves if m["success"])

    @property
    def learned(self) -> int:
        """Moves caught and held with every index within its tolerance (`move_verdict`)."""
        return sum(1 for m in self.moves if move_verdict(m) == "learned")

    def outcome(self) -> str:
        """How many moves were learned: caught and held, and of those within tolerance."""
        caught, learned = self.caught, self.learned
        moves = f"{caught} later move{'' if caught == 1 else 's'}"
        if caught == learned:
            return f"{moves} learned, every index within its tolerance"
        outside = "; ".join(f"move {m['move']}: {', '.join(m['outside_tolerance'])}"
                            for m in self.moves if move_verdict(m) == "caught and held")
        return (f"{moves} caught and held; {learned} of them learned (every index "
                f"within its tolerance), {caught - learned} held outside it ({outside})")


def learn_moves(scenario: Scenario, tree: BehaviourTree, first: dict[str, float],
                on_trial: OnTrial | None = None,
                on_move: Callable[[dict], None] | None = None) -> MovesResult:
    """Learn moves 1 .. continuous.moves - 1 after move 0 was learned with `first`.

    Each record: move, from_bar, to_bar, free_hand, gap and rise (m), success, message,
    start_from (the move whose coefficients it started from), reused (held at its first
    trial), steps, n_trials, coefficients (learned, with the values of continuous.initial that
    no move learns), cost (each current trial's), catch_time, bar_to_bar (s), catch_trial and
    catch_cost (the trial that met the success rule, None when none did), within_tolerance
    (that trial had every index within its tolerance) and outside_tolerance (the indices it
    had outside), notes, rail_events and trials; and that trial's pace and energy (`PACE`,
    `pace_of`). `on_move(record)` after each move.
    """
    ladder, spec = scenario.ladder, move_scenario(scenario)
    runner = ContinuousRunner(spec, tree)  # measures the move's indices
    warm = runner.run_moves(1, plan=[first], seed=scenario.seed)
    out = MovesResult()
    if not warm.moves[0].caught or not warm.starts:
        out.message = (f"move 0's learned coefficients do not catch bar {ladder.start + 1} in "
                       f"continuous locomotion ({warm.stop_reason}): no later move to learn")
        return out
    start, previous = warm.starts[0], dict(runner.coefficients(first))
    jacobian, first_all = None, dict(previous)
    if scenario.continuous.initial:  # the periodic move's designed start
        unknown = sorted(set(scenario.continuous.initial) - set(tree.coefficient_names()))
        if unknown:
            raise ValueError(f"continuous.initial: no behaviour names coefficient "
                             f"'{unknown[0]}'")
        previous = first_all = {**previous, **scenario.continuous.initial}
    fixed = {n: v for n, v in scenario.continuous.initial.items()
             if n not in spec.learning.coefficients}  # designed values no move learns
    done: list[_Learned] = []
    for k in range(1, scenario.continuous.moves):
        move = _learn_move(spec, tree, runner, out.moves, k, start, previous, first_all,
                           jacobian, on_trial)
        tried = 0
        while not move.result.success and tried < scenario.continuous.backtrack and done:
            # the move before is learned into tolerance again from where it started, and
            # this move again from where that catch (or another held one) left the robot
            tried += 1
            again = _backtrack(spec, tree, runner, out.moves, done[-1], first_all, on_trial,
                               tried)
            if again is None:
                break
            relearned, coefficients, index = again
            retry = _learn_move(spec, tree, runner, out.moves[:-1] + [relearned.record], k,
                                relearned.trials.after[_key(coefficients)], coefficients,
                                first_all, jacobian, on_trial)
            note = (f"backtrack {tried}: move {k} was not learned from this move's catch "
                    f"(trial {out.moves[-1]['catch_trial']}); from its trial {index} of "
                    f"{relearned.record['n_trials']} (learned again into tolerance from its "
                    f"start): {'learned' if retry.result.success else 'not learned either'}")
            if retry.result.success:
                relearned.record["notes"] = [*out.moves[-1]["notes"], note]
                relearned.record["rail_events"] = len(relearned.record["notes"])
                out.moves[-1], done[-1], move = relearned.record, relearned, retry
            else:
                out.moves[-1]["notes"].append(note)
                out.moves[-1]["rail_events"] += 1
        record, result, trials = move.record, move.result, move.trials
        record["coefficients"].update(fixed)  # what a replay of the move must take too
        if result.success:
            record.update(pace_of(move.paces, trials.coefficients(result.coefficients)))
        out.moves.append(record)
        done.append(move)
        if on_move is not None:
            on_move(record)
        after = trials.start_after(result.coefficients) if result.success else None
        if after is None:
            before_text = f"; before it, {out.outcome()}" if out.caught else ""
            out.message = f"move {k} not learned: {result.message}{before_text}"
            return out
        start, previous = after, trials.coefficients(result.coefficients)
        if result.jacobian is not None:
            jacobian = result.jacobian
    out.message = out.outcome()
    return out


@dataclass
class _Learned:
    """One later move's learning: where it started, its attempts and their trials, its
    record, and where every held trial left the robot (`trials.after`, all attempts')."""

    k: int
    start: MoveStart
    previous: dict[str, float]
    attempts: list[tuple[int, str, LearnResult]]
    result: LearnResult
    trials: MoveTrials
    record: dict
    paces: dict[tuple, dict]
    relearned: _Learned | None = None  # learned again into tolerance (`_backtrack`)


def _learn_move(spec: Scenario, tree: BehaviourTree, runner: ContinuousRunner,
                done: list[dict], k: int, start: MoveStart, previous: dict[str, float],
                first_all: dict[str, float], jacobian: np.ndarray | None,
                on_trial: OnTrial | None, attempts: list | None = None) -> _Learned:
    """Move k's attempts from `start` (see `learn_moves`); `attempts` already made go on."""
    ladder = spec.ladder
    bar = ladder.start + k
    gap, rise = ladder.gap(bar + 1), ladder.rise(bar + 1)
    starts = _starts(done, k, start.free_hand, gap, rise, previous, first_all)
    attempts = list(attempts or [])
    made = len(attempts)
    paces: dict[tuple, dict] = {}
    after: dict[tuple, MoveStart] = {}
    while len(attempts) - made < min(len(starts), spec.continuous.attempts):
        origin, why, initial = starts[len(attempts) - made]
        trials = MoveTrials(runner, start, initial)
        result = learn(spec, tree, None, on_trial, runner=trials,
                       max_trials=default_budget(spec), any_role=True,
                       jacobian=carried(jacobian, spec.learning.learner, why,
                                        attempts[made:]))
        attempts.append((origin, why, result))
        paces.update(trials.paces)
        after.update(trials.after)
        if result.success:
            break
        if (held := best_held(result, why, len(starts) > len(attempts) - made)) is not None:
            starts.insert(len(attempts) - made, (k, f"attempt {len(attempts)}'s {HELD}",
                                                 {**initial, **held}))
    trials.after = after  # every attempt's held trials' starts
    return _Learned(k, start, previous, attempts, result, trials,
                    _record(k, start, bar, gap, rise, attempts), paces)


def _backtrack(spec: Scenario, tree: BehaviourTree, runner: ContinuousRunner,
               records: list[dict], before: _Learned, first_all: dict[str, float],
               on_trial: OnTrial | None, tried: int
               ) -> tuple[_Learned, dict[str, float], int] | None:
    """`continuous.backtrack`: the move before learned again under catch_and_tolerance from
    where it started (once: at `tried` 1), and the held catch of that learning the move
    after is tried from: the `tried`-th, those with every index within its tolerance first,
    then by cost. (that learning, with a record of all its attempts that takes that catch;
    the catch's coefficients; its trial index); None when there is no such catch."""
    if tried == 1:
        strict = spec.model_copy(update={
            "continuous": spec.continuous.model_copy(update={"success": "catch_and_tolerance"}),
            "learning": spec.learning.model_copy(update={"success": "catch_and_tolerance"})})
        caught = before.trials.coefficients(before.result.coefficients)
        again = _learn_move(strict, tree, runner, records[:-1], before.k, before.start,
                            caught, first_all, None, on_trial, attempts=before.attempts)
        again.paces = {**before.paces, **again.paces}
        again.trials.after = {**before.trials.after, **again.trials.after}
        before.relearned = again
    again = before.relearned
    if again is None:
        return None
    record = again.record
    held = sorted((t for t in record["trials"][len(before.record["trials"]):] if t["held"]
                   and _key(t["coefficients"]) in again.trials.after),
                  key=lambda t: (not all(t["within_tolerance"].values()), t["cost"]))
    if tried > len(held):
        return None
    trial = held[tried - 1]
    _take_catch(record, trial["index"], {n: trial["coefficients"][n]
                                          for n in spec.learning.coefficients})
    record["coefficients"].update({n: v for n, v in spec.continuous.initial.items()
                                   if n not in spec.learning.coefficients})
    record.update(pace_of(again.paces, trial["coefficients"]), success=True)
    return again, dict(trial["coefficients"]), trial["index"]


def _take_catch(record: dict, index: int, coefficients: dict[str, float]) -> None:
    """A move's record with its catch taken from its trial `index` instead."""
    trial = record["trials"][index]
    outside = [n for n, ok in trial["within_tolerance"].items() if not ok]
    record.update(coefficients=coefficients, catch_trial=index, catch_cost=trial["cost"],
                  catch_time=trial.get("catch_time"), bar_to_bar=trial.get("bar_to_bar"),
                  within_tolerance=not outside, outside_tolerance=outside)


def best_held(result: LearnResult, why: str, others: bool = True) -> dict[str, float] | None:
    """The coefficients the next attempt starts from after an attempt that ended with held
    catches outside tolerance (`continuous.success: catch_and_tolerance`): its least-cost
    held trial's, with a fresh W and simplex there; None when it held none, when that trial
    is the one it started from, or when it itself started from an attempt's held catch and
    `others` (starts `_starts` offers) are left: one of them follows then, another region."""
    held = [t for t in result.trials if t.get("held")]
    if not held or (others and why.endswith(HELD)):
        return None
    best = min(held, key=lambda t: t["cost"])
    return None if best["index"] == 0 else dict(best["coefficients"])


def carried(jacobian: np.ndarray | None, learner: str, why: str,
            attempts: Sequence[object]) -> np.ndarray | None:
    """The W a move's attempt is given: the last learned move's, at its first attempt only
    (a retry measures a fresh one); for `damped`, not in a move that starts from a learned
    move of the same hand, gap and rise (`SAME`), whose full simplex cost fewer trials on
    long.yaml's uniform ladder (131 against 229)."""
    if attempts or (learner == "damped" and why == SAME):
        return None
    return jacobian


def _starts(done: list[dict], k: int, side: str, gap: float, rise: float,
            previous: dict[str, float], first: dict[str, float]
            ) -> list[tuple[int, str, dict[str, float]]]:
    """Where move k's learning may start, in order: the last learned move with the same hand,
    gap and rise; the move before; the learned move with the same hand nearest in gap and
    rise; the first move. (move, why, its coefficients), each move once."""
    learned = [r for r in done if r["success"]]
    same_hand = [r for r in learned if r["free_hand"] == SIDE[side]]
    out: list[tuple[int, str, dict[str, float]]] = []
    same = [r for r in same_hand if abs(r["gap"] - gap) < SAME_GEOMETRY
            and abs(r["rise"] - rise) < SAME_GEOMETRY]
    if same:
        out.append((same[-1]["move"], SAME,
                    {**previous, **same[-1]["coefficients"]}))
    out.append((k - 1, "the move before", previous))
    if same_hand:
        near = min(reversed(same_hand), key=lambda r: math.hypot(r["gap"] - gap,
                                                                 r["rise"] - rise))
        out.append((near["move"], "the same hand's nearest in gap and rise",
                    {**previous, **near["coefficients"]}))
    out.append((0, "the first move", first))
    seen: set[int] = set()
    return [s for s in out if not (s[0] in seen or seen.add(s[0]))]


def _record(k: int, start: MoveStart, bar: int, gap: float, rise: float,
            attempts: list[tuple[int, str, LearnResult]]) -> dict:
    """A later move's record: its attempts' trials in one list (indices running on), their
    notes, and a note for each attempt after the first (a safety rail)."""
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
    return {
        "move": k, "from_bar": bar, "to_bar": bar + 1, "free_hand": SIDE[start.free_hand],
        "gap": gap, "rise": rise, "success": result.success, "message": result.message,
        "start_from": origin, "start_why": why, "attempts": len(attempts),
        "reused": bool(result.success and len(trials) == 1),
        "learner": result.learner, "steps": sum(a[2].steps for a in attempts),
        "n_trials": len(trials), "coefficients": result.coefficients,
        "cost": [t["cost"] for t in trials if t["role"] == "current"],
        "catch_time": last.get("catch_time"), "bar_to_bar": last.get("bar_to_bar"),
        "catch_trial": None if won is None else won["index"],
        "catch_cost": None if won is None else won["cost"],
        "within_tolerance": won is not None and not outside, "outside_tolerance": outside,
        "notes": notes, "rail_events": len(notes), "trials": trials,
    }


def plan_for(ladder_axes: list[tuple[float, float]], start_bar: int, first: dict[str, float],
             moves: list[dict], free_hand: str) -> tuple[list[dict[str, float]], list[int]]:
    """Coefficients for every move along a ladder (axes: (y, z) of each bar) from `start_bar`:
    move 0 the first move's; move k the learned move k when there is one, else the learned
    later move with the same hand nearest in (gap, rise) (move 0's when none). Also which
    learned move each one took (0 for the first's)."""
    learned = [m for m in moves if m.get("success", True)]
    side0 = free_hand
    plan, source = [first], [0]
    for k in range(1, len(ladder_axes) - 1 - start_bar):
        bar = start_bar + k
        gap = ladder_axes[bar + 1][0] - ladder_axes[bar][0]
        rise = ladder_axes[bar + 1][1] - ladder_axes[bar][1]
        hand = side0 if k % 2 == 0 else {"left": "right", "right": "left"}[side0]
        same = [m for m in learned if m["move"] == k and abs(m["gap"] - gap) < SAME_GEOMETRY
                and abs(m["rise"] - rise) < SAME_GEOMETRY]
        pool = same or [m for m in learned if m["free_hand"] == hand] or learned
        if not pool:
            plan.append(first)
            source.append(0)
            continue
        best = min(pool, key=lambda m: (np.hypot(m["gap"] - gap, m["rise"] - rise),
                                        abs(m["move"] - k)))
        plan.append({**first, **best["coefficients"]})
        source.append(int(best["move"]))
    return plan, source
