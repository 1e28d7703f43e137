"""Cross-checks of what a run folder holds against the run's scenario and tree: the resolved
configuration, result.json, learned.yaml and a sweep's rows."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario
from brachi.config.checks import coefficient_problems
from brachi.config.loader import (
    SET,
    apply_overrides,
    check_behaviour,
    check_runnable,
    check_scenario,
    validate_model,
)
from brachi.config.yamldoc import Document, Mark, load_yaml, read_bounded
from brachi.runs.jsonfile import MAX_JSON_BYTES, json_problem, parse_json, problem, validate_json
from brachi.runs.records import LearnedFile, SweepRow

__all__ = ["Learned", "check_learned", "check_result", "check_skills", "load_learned",
           "move_problems", "read_sweep_rows", "resolved_models"]


def _under(key: str, problems: list[Problem]) -> ConfigError:
    return ConfigError([p if p.file == SET else Problem(
        p.file, p.line, p.col, f"{key}.{p.path}" if p.path else key, p.message)
        for p in problems])


def resolved_models(path: os.PathLike[str], data: dict[str, Any],
                    overrides: Sequence[str] = ()) -> tuple[Scenario, BehaviourTree]:
    """The scenario (with ``overrides``) and tree of resolved_config.json's ``data``, checked
    as a scenario file and its behaviour file are; problems at 1:1 under ``scenario.`` or
    ``behaviour.``."""
    file = os.fspath(path)
    docs = {key: Document(file, data[key], {"": Mark(file, 1, 1)})
            for key in ("scenario", "behaviour")}
    tree_doc = docs["behaviour"]
    try:
        tree = validate_model(BehaviourTree, tree_doc)
        problems = [*check_behaviour(tree, tree_doc), *check_runnable(tree, tree_doc)]
    except ConfigError as err:
        raise _under("behaviour", err.problems) from None
    if problems:
        raise _under("behaviour", problems)
    doc = apply_overrides(docs["scenario"], overrides)
    try:
        scenario = validate_model(Scenario, doc)
    except ConfigError as err:
        raise _under("scenario", err.problems) from None
    problems = check_scenario(scenario, doc, tree)
    if problems:
        raise _under("scenario", problems)
    return scenario, tree


def check_skills(path: os.PathLike[str], data: dict[str, Any]) -> None:
    """skills.json (`data`, checked against `SkillsFile`): each skill's W, when measured, a
    row per index and a column per coefficient; ConfigError at the place of one not so."""
    for i, skill in enumerate(data["skills"]):
        rows, cols = len(skill["indices"]), len(skill["coefficients"])
        W = skill["W"]
        if W is not None and (len(W) != rows or any(len(row) != cols for row in W)):
            raise ConfigError([json_problem(os.fspath(path), f"skills.{i}.W", f"must be "
                                            f"{rows} rows (its indices) of {cols} numbers "
                                            "(its coefficients)")])


def check_result(path: os.PathLike[str], data: dict[str, Any], scenario: Scenario) -> None:
    """result.json agrees with the run's scenario: its coefficients and every trial's give a
    value to each learned coefficient, every later move's to each coefficient the later moves
    learn (`continuous.coefficients`), and every trial's performance,
    error and within_tolerance one to each index. At the mapping's place in the file."""
    file = os.fspath(path)
    names = scenario.learning.coefficients
    trials = data["trials"]
    places = [("coefficients", data.get("coefficients") or {}, names, "learned coefficient")]
    places += [(f"trials.{i}.coefficients", t["coefficients"], names, "learned coefficient")
               for i, t in enumerate(trials)]
    places += [(f"trials.{i}.{key}", t[key], list(scenario.indices), "index")
               for i, t in enumerate(trials)
               for key in ("performance", "error", "within_tolerance")]
    later = scenario.continuous.coefficients or names  # what the moves after the first learn
    places += [(f"moves.{i}.coefficients", m["coefficients"], later, "learned coefficient")
               for i, m in enumerate(data.get("moves") or [])]
    wrong = [(key, f"no value of the {what} '{missing[0]}'") for key, values, wanted, what
             in places if (missing := [n for n in wanted if n not in values])]
    wrong += move_problems(data.get("moves") or [], scenario)
    if wrong:
        raise ConfigError([json_problem(file, key, message) for key, message in wrong])


def move_problems(moves: Sequence[dict[str, Any]], scenario: Scenario) -> list[tuple[str, str]]:
    """(field, message) of each way the later moves' records (result.json's or learned.yaml's
    ``moves``, already of their record's shape) disagree with the run's scenario: move k is
    the k-th, from bar ladder.start + k to the next bar, by the hand whose turn it is, with
    that gap and rise, and a value for every coefficient the later moves learn; a move
    within tolerance was learned."""
    ladder, first = scenario.ladder, scenario.robot.free_hand
    other = {"left": "right", "right": "left"}[first]
    later = scenario.continuous.coefficients or scenario.learning.coefficients
    wrong = []
    for i, move in enumerate(moves):
        at, k = f"moves.{i}", i + 1
        bar = ladder.start + k
        if move["move"] != k:
            wrong.append((f"{at}.move", f"expected move {k} (the moves in order from 1), got "
                          f"{move['move']}"))
        if (move["from_bar"], move["to_bar"]) != (bar, bar + 1):
            wrong.append((f"{at}.from_bar", f"move {k} goes from bar {bar} to bar {bar + 1} "
                          f"of the run's ladder, got {move['from_bar']} -> {move['to_bar']}"))
        elif bar + 1 < ladder.count and (abs(move["gap"] - ladder.gap(bar + 1)) > 1e-6
                                         or abs(move["rise"] - ladder.rise(bar + 1)) > 1e-6):
            wrong.append((f"{at}.gap", f"bar {bar} -> {bar + 1} of the run's ladder has gap "
                          f"{ladder.gap(bar + 1):g} m and rise {ladder.rise(bar + 1):+g} m, got "
                          f"{move['gap']:g} and {move['rise']:+g}"))
        if bar + 1 >= ladder.count:
            wrong.append((f"{at}.to_bar", f"the run's ladder has no bar {bar + 1} (it has "
                          f"{ladder.count} bars)"))
        hand = first if k % 2 == 0 else other
        if move["free_hand"] != hand:
            wrong.append((f"{at}.free_hand", f"move {k} is the {hand} hand's (the hands take "
                          f"turns from robot.free_hand, {first}), got {move['free_hand']}"))
        missing = [n for n in later if n not in move["coefficients"]]
        if missing:
            wrong.append((f"{at}.coefficients", f"no value of the learned coefficient "
                          f"'{missing[0]}'"))
        if move.get("within_tolerance") and not move["success"]:
            wrong.append((f"{at}.within_tolerance", "a move within tolerance is one that was "
                          "caught and held (success: true)"))
    return wrong



def read_sweep_rows(path: os.PathLike[str],
                    cells: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """The finished cells sweep.jsonl records; a last line a kill cut short (no newline at
    its end) is left out, its cell runs again. ConfigError at the line of a record that is
    not JSON, not a cell's, or (given the sweep's ``cells`` ids) of no cell of the sweep."""
    file = os.fspath(path)
    raw = read_bounded(file, MAX_JSON_BYTES, f"{MAX_JSON_BYTES // 1_000_000} MB")
    rows = []
    known = None if cells is None else set(cells)
    for number, line in enumerate(raw.decode("utf-8", "replace").split("\n")[:-1], start=1):
        row = parse_json(line, file, number)
        validate_json(SweepRow, row, file, number, line)
        if known is not None and row["cell"] not in known:
            raise problem(file, number, 1, "cell", f"{row['cell']!r} is no cell of the sweep "
                           "(was the sweep file changed since?): resuming would mix two sweeps")
        rows.append(row)
    return rows



@dataclass(frozen=True)
class Learned:
    """The coefficients of a learned.yaml and its later moves (each move's record, with its
    ``coefficients``)."""

    coefficients: dict[str, float]
    moves: list[dict[str, Any]]


def check_learned(doc: Document, tree: BehaviourTree) -> list[Problem]:
    """Every coefficient (the moves' too) is named by a behaviour of ``tree``, and timing
    coefficients are above 0 and where Eq. 2 moves their onset (`coefficient_problems`);
    what is not a mapping or a number is left to the schema."""
    data = doc.data if isinstance(doc.data, dict) else {}
    moves = data.get("moves") if isinstance(data.get("moves"), list) else []
    sections = [("coefficients", data.get("coefficients"))] + [
        (f"moves.{i}.coefficients", m.get("coefficients")) for i, m in enumerate(moves)
        if isinstance(m, dict)]
    problems = []
    for prefix, values in sections:
        if not isinstance(values, dict):
            continue
        numbers = {k: v for k, v in values.items()
                   if isinstance(v, int | float) and not isinstance(v, bool)}
        for name, message, key in coefficient_problems(
                {k: numbers.get(k, 1.0) for k in values}, tree):
            problems.append(doc.problem(f"{prefix}.{name}", message, key=key))
    return problems


def load_learned(path: str | os.PathLike[str], tree: BehaviourTree,
                 scenario: Scenario | None = None) -> Learned:
    """learned.yaml (or a file like it) checked against ``tree`` and, given the run's
    ``scenario``, its later moves against the scenario (`move_problems`); ConfigError at the
    line of each bad value."""
    doc = load_yaml(path)
    problems = check_learned(doc, tree)
    try:
        spec = validate_model(LearnedFile, doc)
    except ConfigError as err:  # every problem at once, in the file's order
        problems = [*err.problems, *problems]
    else:
        if scenario is not None:
            problems += [doc.problem(key, message) for key, message in
                         move_problems([m.model_dump() for m in spec.moves], scenario)]
    if problems:
        once = {(p.line, p.col): p for p in reversed(problems)}
        raise ConfigError(sorted(once.values(), key=lambda p: (p.line, p.col)))
    moves = [{**m.model_dump(), "coefficients": dict(m.coefficients)} for m in spec.moves]
    return Learned({k: float(v) for k, v in spec.coefficients.items()}, moves)

