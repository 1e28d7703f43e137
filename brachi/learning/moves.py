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
from typing import Protocol

import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.continuous import ContinuousRunner, MoveStart
from brachi.engine.situation import Situation, move_situation
from brachi.learning.backtrack import backtracked
from brachi.learning.move_record import SIDE, move_record
from brachi.learning.move_trials import PACE, MoveTrials, move_scenario
from brachi.learning.session import (
    LearnResult,
    OnTrial,
    TrialLog,
    default_budget,
    learn,
    trial_seed,
)
from brachi.learning.skills import (
    Prediction,
    SkillBook,
    prediction_record,
    skill_of,
    within_bounds,
)
from brachi.learning.verdicts import move_verdict
from brachi.measure.targets import at_geometry, resolved
from brachi.runs.records import fingerprint

__all__ = ["PACE", "MoveLog", "MoveTrials", "MovesResult", "carried", "learn_moves",
           "move_scenario", "plan_for", "SAME_GEOMETRY"]

SAME_GEOMETRY = 1e-3  # m: moves whose gap and rise differ less are the same move
SAME = "the same hand, gap and rise"  # why a move starts from a learned move's coefficients
HELD = "best held catch, outside tolerance"  # why a retry starts from an attempt's own trial
PREDICTED = "the skills' prediction"  # why a move's first attempt starts where it starts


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
                on_move: Callable[[dict], None] | None = None,
                log: MoveLog | None = None, resume: Sequence[dict] = (),
                skills: SkillBook | None = None) -> MovesResult:
    """Learn moves 1 .. continuous.moves - 1 after move 0 was learned with `first`.

    Each record: move, from_bar, to_bar, free_hand, gap and rise (m), success, message,
    start_from (the move whose coefficients it started from), reused (held at its first
    trial), steps, n_trials, coefficients (learned, with the values of continuous.initial that
    no move learns), cost (each current trial's), catch_time, bar_to_bar (s), catch_trial and
    catch_cost (the trial that met the success rule, None when none did), within_tolerance
    (that trial had every index within its tolerance) and outside_tolerance (the indices it
    had outside), notes, rail_events and trials; and that trial's pace and energy (`PACE`).
    `on_move(record)` after each move. log: where each attempt's trials go as they come
    (`MoveLog`); resume: the trials a killed run recorded (`brachi.runs.trials.MovesLog`'s
    lines, with their move and attempt), fed back to each attempt's learner and checked as a
    first move's are; a recorded held catch that a move goes on from is run again once, to
    start the next move from the very state it left (a ConfigError if it is not the same).
    skills: a model of skills (`brachi.learning.skills.SkillBook`): each move's first attempt
    starts from its prediction, and each move learned is one skill more.
    """
    ladder, spec = scenario.ladder, move_scenario(scenario)
    runner = ContinuousRunner(spec, tree)  # measures the move's indices
    warm = runner.run_moves(1, plan=[first], seed=scenario.seed)
    out = MovesResult()
    if not warm.moves[0].caught or not warm.starts:
        out.message = (f"move 0's learned coefficients do not catch bar {ladder.start + 1} in "
                       f"continuous locomotion ({warm.stop_reason}): no later move to learn")
        return out
    session = MoveSession(spec, tree, runner, on_trial, log, resume, fingerprint(scenario, tree),
                          skills)
    start, previous = warm.starts[0], dict(runner.coefficients(first))
    previous, fixed = _designed_start(scenario, tree, spec, previous)
    jacobian, first_all = None, dict(previous)
    done: list[Learned] = []
    for k in range(1, scenario.continuous.moves):
        move = session.learn_move(out.moves, k, start, previous, first_all, jacobian)
        move = backtracked(session, out.moves, done, move, first_all, jacobian)
        record, result, trials = move.record, move.result, move.trials
        record["coefficients"].update(fixed)  # what a replay of the move must take too
        if result.success:
            record.update(trials.pace(result.coefficients))
        out.moves.append(record)
        done.append(move)
        session.learned(move)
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


def _designed_start(scenario: Scenario, tree: BehaviourTree, spec: Scenario,
                    previous: dict[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """`continuous.initial` over move 0's coefficients: where the later moves start (the
    periodic move's designed start), and its values no later move learns."""
    initial = scenario.continuous.initial
    unknown = sorted(set(initial) - set(tree.coefficient_names()))
    if unknown:
        raise ValueError(f"continuous.initial: no behaviour names coefficient '{unknown[0]}'")
    fixed = {n: v for n, v in initial.items() if n not in spec.learning.coefficients}
    return {**previous, **initial}, fixed


class MoveLog(Protocol):
    """Where the later moves' trials go as they come: `attempt(move, n)` is the `TrialLog`
    of attempt n of move `move`."""

    def attempt(self, move: int, attempt: int) -> TrialLog: ...


@dataclass
class Learned:
    """One later move's learning: where it started, its attempts and their trials, its
    record, and where every held trial left the robot (`trials.after`, all attempts')."""

    k: int
    start: MoveStart
    previous: dict[str, float]
    attempts: list[tuple[int, str, LearnResult]]
    result: LearnResult
    trials: MoveTrials
    record: dict
    relearned: Learned | None = None  # learned again into tolerance (`backtracked`)
    taken: set[tuple] = field(default_factory=set)  # its catches a backtrack took
    origins: set[tuple] = field(default_factory=set)  # its trials learned again from


class MoveSession:
    """The later moves' learning as it goes: each move's attempts (`learn_move`), numbered
    per move across its learnings (a backtrack's too) for the log, and the recorded trials
    fed back to them."""

    def __init__(self, spec: Scenario, tree: BehaviourTree, runner: ContinuousRunner,
                 on_trial: OnTrial | None, log: MoveLog | None, resume: Sequence[dict],
                 stamp: str, skills: SkillBook | None = None) -> None:
        self.spec, self.tree, self.runner, self.on_trial = spec, tree, runner, on_trial
        self.log, self.stamp, self.skills = log, stamp, skills
        self.kind = ("later", list(spec.learning.coefficients), list(spec.indices))
        self.made: dict[int, int] = {}  # move -> attempts made (logged) so far
        self.recorded: dict[tuple[int, int], list[dict]] = {}
        for entry in resume:  # each attempt's records as its learn() wrote them
            self.recorded.setdefault((entry["move"], entry["attempt"]), []).append(
                {k: v for k, v in entry.items() if k not in ("move", "attempt")})

    def learn_move(self, done: list[dict], k: int, start: MoveStart,
                   previous: dict[str, float], first_all: dict[str, float],
                   jacobian: np.ndarray | None, attempts: list | None = None,
                   spec: Scenario | None = None, origin: str | None = None) -> Learned:
        """Move k's attempts from `start`, from each start `_starts` offers in turn until
        one meets the success rule (up to continuous.attempts); `attempts` already made go
        on (a backtrack's learning again); `spec`: another success rule's; `origin`: why it
        starts from `previous` alone (a backtrack's learning again from one of its trials).
        With skills, an attempt from their prediction (`warm`, with its W) comes first, when
        it is no flagged guess."""
        spec = spec or self.spec
        ladder = spec.ladder
        bar = ladder.start + k
        gap, rise = ladder.gap(bar + 1), ladder.rise(bar + 1)
        here = at_geometry(spec, gap, rise)  # the move's targets p*
        situation = move_situation(self.runner, bar, start.free_hand, start.state)
        starts = ([(k, origin, previous)] if origin else
                  _starts(done, k, start.free_hand, gap, rise, previous, first_all))
        prediction = self._prediction(situation) if attempts is None else None
        if prediction is not None:
            starts.insert(0, (k, PREDICTED, {**previous, **prediction.coefficients}))
        attempts = list(attempts or [])
        made, kept = len(attempts), None
        allowed = spec.continuous.attempts + (prediction is not None)
        while len(attempts) - made < min(len(starts), allowed):
            origin, why, initial = starts[len(attempts) - made]
            trials = MoveTrials(self.runner, start, initial, here.indices)
            warm = why == PREDICTED
            result = self._attempt(here, k, trials, prediction.W if warm else carried(
                jacobian, spec.learning.learner, why, attempts[made + (prediction is not None):]),
                "warm" if warm else None)
            attempts.append((origin, why, result))
            if kept is not None:
                trials.merge(kept)  # every attempt's held trials' starts
            kept = trials
            if result.success:
                break
            if (held := best_held(result, why, len(starts) > len(attempts) - made)) is not None:
                starts.insert(len(attempts) - made, (k, f"attempt {len(attempts)}'s {HELD}",
                                                     {**initial, **held}))
        record = move_record(k, start, bar, gap, rise, attempts, situation.record(),
                             resolved(here))
        if prediction is not None:
            record["prediction"] = prediction_record(prediction)
        return Learned(k, start, previous, attempts, result, trials, record)

    def _prediction(self, situation: Situation) -> Prediction | None:
        """The skills' prediction for this situation, None without skills of this kind or
        when it is flagged (too far from every skill to take)."""
        if self.skills is None:
            return None
        prediction = self.skills.predict(*self.kind, situation)
        if prediction is None or prediction.flagged:
            return None
        return within_bounds(prediction, self.spec, self.tree)

    def learned(self, move: Learned) -> None:
        """A move learned: one more skill for the moves after it (with skills)."""
        record = move.record
        if self.skills is not None and record["success"] and record["within_tolerance"]:
            names, indices = self.kind[1], self.kind[2]
            self.skills.add(skill_of(record, "later", names, indices,
                                     f"this run: move {record['move']}"))

    def _attempt(self, spec: Scenario, k: int, trials: MoveTrials,
                 jacobian: np.ndarray | None, learner: str | None = None) -> LearnResult:
        """One attempt of move k's learning, logged as the move's next attempt, its
        recorded trials (resuming) fed back and its recorded held ones kept to run again."""
        n = self.made[k] = self.made.get(k, 0) + 1
        recorded = self.recorded.get((k, n), [])
        log = self.log.attempt(k, n) if self.log else None
        for entry in recorded:
            if entry["held"]:
                trials.keep(entry, trial_seed(spec.seed, entry["index"]),
                            log.name if log else "moves.jsonl")
        return learn(spec, self.tree, log, self.on_trial, runner=trials, learner=learner,
                     max_trials=default_budget(spec), any_role=True, resume=recorded,
                     jacobian=jacobian, stamp=self.stamp)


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
