"""trials.jsonl: a line per trial, written as each ends (`TrialLog`) and read back whole
(`read_trials`), each line checked against `brachi.runs.records.TrialRecord`."""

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
from brachi.runs.names import TRIALS
from brachi.runs.records import TrialRecord

__all__ = ["TrialLog", "read_trials"]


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


def read_trials(path: Path) -> list[dict]:
    """The trials a trials.jsonl holds, in order; a last line a kill cut short (no newline at
    its end) is left out. ConfigError when a line is not a trial of index 0, 1, ... in turn.
    No file: no trials."""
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
        validate_json(TrialRecord, entry, str(path), number, line)
        if entry["index"] != number - 1:
            raise ConfigError([Problem(str(path), number, 1, "index",
                                       f"expected the record of trial {number - 1}")])
        trials.append(entry)
    return trials
