"""trials.jsonl and moves.jsonl: a line per trial, written as each ends (`TrialLog`, and
`MovesLog` for the later moves' trials) and read back whole (`read_trials`), each line
checked against its record (`brachi.runs.records.TrialRecord`, `MoveTrialRecord`)."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import IO

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario
from brachi.config.yamldoc import read_bounded
from brachi.runs.atomic import write_atomic
from brachi.runs.jsonfile import MAX_JSON_BYTES, parse_json, validate_json
from brachi.runs.names import MOVES, TRIALS
from brachi.runs.records import MoveTrialRecord, TrialRecord

__all__ = ["MovesLog", "TrialLog", "read_trials"]


class TrialLog:
    """trials.jsonl as a learn run writes it (what `brachi.learning.session.learn` is given
    as its log): opened once, with resolved_config.json written beside it; resuming, only
    once every recorded trial was found to be the one the learner asks for (a refused
    resume changes nothing), the recorded trials rewritten whole (without a line a kill
    may have cut short); then a line per trial, flushed as it ends."""

    def __init__(self, folder: Path, scenario: Scenario, tree: BehaviourTree,
                 write_config: Callable[[Scenario, BehaviourTree], object]) -> None:
        self.path, self.scenario, self.tree = folder / TRIALS, scenario, tree
        self.write_config = write_config  # resolved_config.json, what `brachi report` reads
        self.name = str(self.path)  # where problems with its records are reported
        self.handle: IO[str] | None = None

    def open(self, recorded: Sequence[dict]) -> None:
        self.write_config(self.scenario, self.tree)
        if recorded:
            write_atomic(self.path, "".join(json.dumps(e) + "\n" for e in recorded))
        self.handle = open(self.path, "a" if recorded else "w", encoding="utf-8")  # noqa: SIM115

    def write(self, entry: dict) -> None:
        self.handle.write(json.dumps(entry) + "\n")
        self.handle.flush()

    def close(self) -> None:
        if self.handle is not None:
            self.handle.close()
            self.handle = None


class MovesLog:
    """moves.jsonl as the later moves' learning writes it: a line per trial, flushed as it
    ends, each move's attempts writing through `attempt(move, n)` (what
    `brachi.learning.moves.learn_moves` is given). Resuming, the file holds the recorded
    trials (`start`) and is rewritten whole from them (without a line a kill cut short) only
    when the first new trial comes or the learning ends: until then a refused resume has
    changed nothing. A new trial while an attempt with recorded trials has not been reached
    yet (in the run's order, a backtrack's too) is an error: resuming went another way than
    the run."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / MOVES
        self.name = str(self.path)
        self.recorded: list[dict] = []
        self.groups: dict[tuple[int, int], int] = {}  # recorded (move, attempt) -> first line
        self.reached: set[tuple[int, int]] = set()  # (move, attempt) the learning began
        self.handle: IO[str] | None = None

    def start(self, recorded: Sequence[dict]) -> None:
        self.recorded = list(recorded)
        self.groups = {}
        for line, entry in enumerate(self.recorded, start=1):
            self.groups.setdefault((entry["move"], entry["attempt"]), line)

    def attempt(self, move: int, attempt: int) -> _AttemptLog:
        self.reached.add((move, attempt))
        return _AttemptLog(self, move, attempt)

    def write(self, entry: dict) -> None:
        ahead = next((g for g in self.groups if g not in self.reached), None)
        if ahead is not None:  # a few attempts to look through, not every recorded line
            raise ConfigError([Problem(self.name, self.groups[ahead], 1, "move",
                                       f"move {entry['move']} (attempt {entry['attempt']}) "
                                       f"runs a trial it did not record, before the recorded "
                                       f"trials of move {ahead[0]} (attempt {ahead[1]}): "
                                       "resuming went another way than the run")])
        self._open()
        self.handle.write(json.dumps(entry) + "\n")
        self.handle.flush()

    def _open(self) -> None:
        if self.handle is None:
            write_atomic(self.path, "".join(json.dumps(e) + "\n" for e in self.recorded))
            self.handle = open(self.path, "a", encoding="utf-8")  # noqa: SIM115

    def close(self, whole: bool = True) -> None:
        """The file as the learning left it: the recorded trials at least (`whole`), or, after
        an error, as it was (with the lines already written)."""
        if whole:
            self._open()
        if self.handle is not None:
            self.handle.close()
            self.handle = None


class _AttemptLog:
    """One attempt of one later move's learning, as a `brachi.learning.session.TrialLog`: its
    records go into moves.jsonl with the move and the attempt first."""

    def __init__(self, log: MovesLog, move: int, attempt: int) -> None:
        self.log, self.move, self.attempt = log, move, attempt
        self.name = log.name

    def open(self, recorded: Sequence[dict]) -> None:
        pass  # the moves' log is opened once, for every attempt

    def write(self, entry: dict) -> None:
        self.log.write({"move": self.move, "attempt": self.attempt, **entry})

    def close(self) -> None:
        pass


def read_trials(path: Path, record: type[TrialRecord] = TrialRecord) -> list[dict]:
    """The trials a trials.jsonl (or, with `record` MoveTrialRecord, a moves.jsonl) holds, in
    order; a last line a kill cut short (no newline at its end) is left out. ConfigError
    when a line is not a trial of index 0, 1, ... in turn (in moves.jsonl: of each move's
    attempts in turn, moves and attempts in order). No file: no trials."""
    if not path.is_file():
        return []
    raw = read_bounded(str(path), MAX_JSON_BYTES, f"{MAX_JSON_BYTES // 1_000_000} MB")
    lines = raw.decode("utf-8", "replace").split("\n")[:-1]  # last piece: cut short
    trials = []
    for number, line in enumerate(lines, start=1):
        try:
            entry = parse_json(line, str(path), number)
        except ConfigError as err:
            raise ConfigError([replace(p, message=p.message.replace(
                "not JSON", "not a JSON trial record")) for p in err.problems]) from None
        validate_json(record, entry, str(path), number, line)
        expected = _next(trials, entry) if record is MoveTrialRecord else number - 1
        if expected is None:
            raise ConfigError([Problem(str(path), number, 1, "move", "a trial of a move or an "
                                       "attempt out of order (the moves from 1, each move's "
                                       "attempts from 1, in turn)")])
        if entry["index"] != expected:
            raise ConfigError([Problem(str(path), number, 1, "index",
                                       f"expected the record of trial {expected}")])
        trials.append(entry)
    return trials


def _next(before: list[dict], entry: dict) -> int | None:
    """The index the moves.jsonl line `entry` must have after the lines `before`: the next
    of its move's attempt, 0 for a new attempt or move; None (no index fits) when its move
    or attempt comes out of order. A move's next attempt may also follow the move after it
    (a backtrack learns the move before again) or the move before it (and then the move
    again from there)."""
    if not before:
        return 0 if (entry["move"], entry["attempt"]) == (1, 1) else None
    last = before[-1]
    here, there = (entry["move"], entry["attempt"]), (last["move"], last["attempt"])
    if here == there:
        return last["index"] + 1
    if here in ((last["move"], last["attempt"] + 1), (last["move"] + 1, 1)):
        return 0
    if abs(entry["move"] - last["move"]) != 1:
        return None
    made = max((line["attempt"] for line in before if line["move"] == entry["move"]), default=0)
    return 0 if made and entry["attempt"] == made + 1 else None
