"""One loader per kind of run-folder file, each with a schema: bad content is a ConfigError
at ``PATH:LINE:COL: field: message`` (a JSON syntax error at its line and column, a schema
error at 1:1 with its field; learned.yaml at the line of the value).

`brachi.runs.folder.RunFolder` reads its files through these; nothing else parses them.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario
from brachi.config.loader import (
    SET,
    _message,
    _validate,
    apply_overrides,
    check_behaviour,
    check_runnable,
    check_scenario,
    timing_names,
)
from brachi.config.models import Finite, Int
from brachi.config.yamldoc import Document, Mark, _hint, load_yaml, parse_yaml, read_bounded
from brachi.control import timing_range

__all__ = ["MAX_JSON_BYTES", "Learned", "binary_problem", "check_learned", "check_result",
           "check_states", "check_strobe_arrays", "check_trial_arrays", "json_problem",
           "load_learned", "move_outcome", "move_verdict", "outside_note",
           "parse_json", "read_json", "read_sweep_rows", "resolved_models", "state_files",
           "validate_json"]

MAX_JSON_BYTES = 256_000_000  # a run of 10 000 trials writes about 35 MB of result.json


def _problem(file: str, line: int, col: int, path: str, message: str) -> ConfigError:
    return ConfigError([Problem(file, line, col, path, message)])


def parse_json(text: str, file: str, line: int = 1) -> Any:
    """JSON data of ``text`` (line ``line`` of ``file``); ConfigError at the error's place."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise _problem(file, line + err.lineno - 1, err.colno, "",
                       f"not JSON: {err.msg}") from None
    except RecursionError:
        raise _problem(file, line, 1, "", "not JSON brachi reads: nested too deep") from None
    except ValueError as err:  # an integer of thousands of digits
        raise _problem(file, line, 1, "", f"not JSON brachi reads: {err}") from None


def read_json(path: str | os.PathLike[str]) -> Any:
    """A JSON file's data: ConfigError when it is missing, over MAX_JSON_BYTES, not UTF-8 or
    not JSON."""
    file = os.fspath(path)
    if not os.path.isfile(file):
        raise _problem(file, 1, 1, "", "not found: give a run folder written by `brachi learn`")
    raw = read_bounded(file, MAX_JSON_BYTES, f"{MAX_JSON_BYTES // 1_000_000} MB")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise _problem(file, raw.count(b"\n", 0, err.start) + 1, 1, "",
                       "file is not UTF-8 text") from None
    return parse_json(text, file)


def validate_json(model: type[BaseModel], data: Any, file: str, line: int = 1,
                  text: str | None = None) -> BaseModel:
    """``data`` checked against ``model``; ConfigError naming each field, at its value's
    place in ``text`` (the JSON ``data`` came from, starting at ``line``; the whole file when
    not given) where that can be told, else at ``file:line:1``."""
    if not isinstance(data, dict):
        raise _problem(file, line, 1, "", f"must be a JSON object (a mapping), got "
                       f"{type(data).__name__ if data is not None else 'null'}")
    try:
        return model.model_validate(data)
    except ValidationError as err:
        places = _json_places(file, line, text)
        problems = []
        for e in err.errors(include_url=False):
            path = ".".join(str(p) for p in e["loc"])
            problems.append(places.problem(path, _message(e), key=e["type"] == "extra_forbidden")
                            if places is not None else Problem(file, line, 1, path, _message(e)))
        raise ConfigError(problems) from None


def _json_places(file: str, line: int, text: str | None) -> Document | None:
    """Where each value of a JSON text is (JSON is YAML to brachi's reader, which keeps
    positions), or None where that cannot be told: a text over the reader's 1 MB, a file
    gone, or JSON the YAML reader takes otherwise."""
    try:
        if text is None:
            with open(file, encoding="utf-8") as handle:
                text = handle.read(1_000_001)
        return parse_yaml(text, file, line=line) if len(text) <= 1_000_000 else None
    except (OSError, UnicodeDecodeError, ConfigError):
        return None


def json_problem(file: str, path: str, message: str) -> Problem:
    """A problem of the value at ``path`` of a JSON file, at its line and column (1:1 where
    that cannot be told)."""
    places = _json_places(file, 1, None)
    return places.problem(path, message) if places is not None else \
        Problem(file, 1, 1, path, message)


class _Open(BaseModel):
    """A record: the fields readers rely on are checked; the others are kept as they are."""

    model_config = ConfigDict(extra="allow", strict=True, defer_build=True)


class ConfigFile(BaseModel):
    """config.json: how a learn run was started."""

    model_config = ConfigDict(extra="forbid", strict=True, defer_build=True)
    scenario_file: str
    overrides: list[str]
    learner: str | None = None
    max_trials: int | None = Field(default=None, ge=1)


class ResolvedFile(_Open):
    """resolved_config.json: the scenario and the behaviour tree as the run used them."""

    scenario: dict[str, Any]
    behaviour: dict[str, Any]


Number = float | None  # NaN and null are how a trial that failed records some numbers


class TrialRecord(_Open):
    """A line of trials.jsonl, an entry of result.json's trials: what resuming feeds back."""

    index: int = Field(ge=0)
    step: int = Field(ge=0)
    role: str
    coefficients: dict[str, float]
    performance: dict[str, Number]
    error: dict[str, Number]
    within_tolerance: dict[str, bool]
    cost: Number
    caught: bool
    held: bool
    catch_time: Number
    release_time: Number
    bar_to_bar: Number
    failure: str | None
    closest_approach: Number
    approach_speed: Number
    approach_misalignment: Number
    catch_work: Number
    catch_peak_force: Number
    peak_joint_speed: dict[str, Number]
    peak_torque: dict[str, Number]


class MoveRecord(_Open):
    """An entry of result.json's ``moves``: a later move, as `brachi.learning.moves` learned
    it (what the report's table and figure show)."""

    move: int
    from_bar: int
    to_bar: int
    free_hand: str
    gap: float
    rise: float
    success: bool
    n_trials: int = Field(ge=0)
    steps: int = Field(ge=0)
    start_from: int
    start_why: str
    rail_events: int = Field(ge=0)
    bar_to_bar: Number
    coefficients: dict[str, float]


def move_verdict(move: dict[str, Any]) -> str:
    """A later move's record (result.json's ``moves``) in a word: "learned" only for a held
    catch with every index within its tolerance, "caught and held" for one outside it (or a
    record written before moves kept `within_tolerance`)."""
    if not move["success"]:
        return "not learned"
    return "learned" if move.get("within_tolerance") else "caught and held"


def outside_note(move: dict[str, Any]) -> str:
    """Why a held catch is not learned: the indices outside tolerance ("" when none)."""
    if not (move["success"] and move.get("outside_tolerance")):
        return ""
    return (f"not learned: {', '.join(move['outside_tolerance'])} outside tolerance at the "
            f"catch (cost {move['catch_cost']:.2f})")


def move_outcome(move: dict[str, Any]) -> str:
    """`move_verdict`, and `outside_note` when there is one."""
    note = outside_note(move)
    return f"{move_verdict(move)}, {note}" if note else move_verdict(move)


class ResultFile(_Open):
    """result.json: the outcome of a learn run. ``trials`` is there once the run finished."""

    success: bool
    trials: list[TrialRecord] | None = None
    n_trials: int | None = Field(default=None, ge=0)
    coefficients: dict[str, float] | None = None
    moves: list[MoveRecord] | None = None
    scenario: str | None = None
    message: str | None = None
    notes: list[str] | None = None
    wall_time: Number = None
    meta: dict[str, Any] | None = None


class _Saved(_Open):
    file: str  # in the run folder, e.g. states/first.npz


class _StateTrial(_Saved):
    index: int = Field(ge=0)
    step: int = Field(ge=0)
    exact: bool
    differences: dict[str, Any]


class _StateTrials(_Open):
    first: _StateTrial
    final: _StateTrial


class StatesFile(_Open):
    """states/states.json: the trials re-run for the report and their arrays' files."""

    trials: _StateTrials
    skipped: dict[str, str]
    strobe: _Saved | None = None
    free_hand: str  # the free hand's marker, a name of the trials' track_names
    learned_joints: dict[str, list[str]]  # joint -> ['coordinator/behaviour', ...]


def check_states(path: os.PathLike[str], data: dict[str, Any]) -> None:
    """Every arrays file states.json names (relative to the run folder) exists."""
    folder = os.path.dirname(os.path.dirname(os.fspath(path)))
    problems = [Problem(os.fspath(path), 1, 1, key, f"no such file '{file}' in the run folder")
                for key, file in state_files(data)
                if not os.path.isfile(os.path.join(folder, file))]
    if problems:
        raise ConfigError(problems)


def state_files(data: dict[str, Any]) -> list[tuple[str, str]]:
    """(field of states.json, arrays file it names) of each trial and the strobe."""
    named = [(f"trials.{k}.file", data["trials"][k]["file"]) for k in ("first", "final")]
    if data.get("strobe") is not None:
        named.append(("strobe.file", data["strobe"]["file"]))
    return named


# ------------------------------------------------------------------ npz files of states/

# name -> (dtype kinds accepted, shape: a number, or a letter every array shares). The order
# is the files' own: a letter takes its size from the first array that has it.
NUMBER = "fiu"
TRIAL_ARRAYS: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "time": (NUMBER, ("T",)), "set_point": (NUMBER, ("T", "nu")),
    "planned": (NUMBER, ("T", "nu")), "actual": (NUMBER, ("T", "nu")),
    "torque": (NUMBER, ("T", "nu")), "torque_limit": (NUMBER, ("nu", 2)),
    "joints": ("U", ("nu",)), "track_time": (NUMBER, ("K",)), "track_names": ("U", ("P",)),
    "track_points": (NUMBER, ("P", "K", 3)), "qpos_time": (NUMBER, ("K",)),
    "qpos": (NUMBER, ("K", "nq")), "catch_time": (NUMBER, ()), "release_time": (NUMBER, ()),
    "index": ("iu", ()), "seed": ("iu", ()),
}
STROBE_ARRAYS: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "frames": ("u", ("F", "H", "W", 3)), "background": ("u", ("H", "W", 3)),
    "times": (NUMBER, ("F",)),
}
_KINDS = {NUMBER: "numbers", "iu": "integers", "U": "text", "u": "8-bit pixels (uint8)"}


def binary_problem(file: str, path: str, message: str) -> Problem:
    """A problem of a binary file: no line or column (printed ``PATH: field: message``)."""
    return Problem(file, 0, 0, path, message)


def check_arrays(file: str, arrays: dict[str, Any],
                 spec: dict[str, tuple[str, tuple[str | int, ...]]],
                 at_least: dict[str, int] | None = None) -> list[Problem]:
    """Each array of ``spec`` is in ``arrays``, of its kind and shape (a letter of the shape the
    same size in every array; ``at_least``: its least size); a problem per array that is not."""
    sizes: dict[str, tuple[int, str]] = {}
    problems = []
    for name, (kinds, shape) in spec.items():
        if name not in arrays:
            problems.append(binary_problem(file, name, "missing: a report's capture writes it"))
            continue
        array = arrays[name]
        if array.dtype.kind not in kinds:
            problems.append(binary_problem(file, name, f"must hold {_KINDS[kinds]}, got "
                                           f"dtype {array.dtype}"))
            continue
        if kinds == "u" and array.dtype.itemsize != 1:
            problems.append(binary_problem(file, name, f"must hold 8-bit pixels (uint8), got "
                                           f"dtype {array.dtype}"))
            continue
        wanted = "(" + ", ".join(str(d) for d in shape) + ("," if len(shape) == 1 else "") + ")"
        if array.ndim != len(shape):
            problems.append(binary_problem(file, name, f"must have shape {wanted}, got "
                                           f"{tuple(array.shape)}"))
            continue
        for dim, size in zip(shape, array.shape, strict=True):
            if isinstance(dim, int):
                bad = None if size == dim else f"{dim}"
            elif dim in sizes:
                bad = None if size == sizes[dim][0] else \
                    f"{dim} = {sizes[dim][0]} (from {sizes[dim][1]})"
            else:
                sizes[dim] = (size, name)
                least = (at_least or {}).get(dim, 0)
                bad = None if size >= least else f"{dim} >= {least}"
            if bad is not None:
                problems.append(binary_problem(file, name, f"must have shape {wanted} with "
                                               f"{bad}, got {tuple(array.shape)}"))
                break
    return problems


def check_trial_arrays(file: str, arrays: dict[str, Any], free_hand: str) -> None:
    """A trial's npz file (`brachi.report.capture.trial_arrays`): every array, of its kind and
    shape; a track (K > 0) follows the free hand, ``cog`` and ``com``. ConfigError naming each
    array that is not so."""
    problems = check_arrays(file, arrays, TRIAL_ARRAYS)
    if not problems and arrays["track_time"].size:
        names = [str(n) for n in arrays["track_names"]]
        problems = [binary_problem(file, "track_names", f"has no point '{point}' (the report "
                                   "draws it)") for point in (free_hand, "cog", "com")
                    if point not in names]
    if problems:
        raise ConfigError(problems)


def check_strobe_arrays(file: str, arrays: dict[str, Any]) -> None:
    """The strobe's npz file: at least one frame, the empty scene the frames' size, and a
    time (s) per frame. ConfigError naming each array that is not so."""
    problems = check_arrays(file, arrays, STROBE_ARRAYS, at_least={"F": 1, "H": 1, "W": 1})
    if problems:
        raise ConfigError(problems)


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
        tree = _validate(BehaviourTree, tree_doc)
        problems = [*check_behaviour(tree, tree_doc), *check_runnable(tree, tree_doc)]
    except ConfigError as err:
        raise _under("behaviour", err.problems) from None
    if problems:
        raise _under("behaviour", problems)
    doc = apply_overrides(docs["scenario"], overrides)
    try:
        scenario = _validate(Scenario, doc)
    except ConfigError as err:
        raise _under("scenario", err.problems) from None
    problems = check_scenario(scenario, doc, tree)
    if problems:
        raise _under("scenario", problems)
    return scenario, tree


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
    if wrong:
        raise ConfigError([json_problem(file, key, message) for key, message in wrong])


class SweepRow(_Open):
    """A line of a sweep's sweep.jsonl: one finished cell."""

    cell: str
    success: bool
    trials: int = Field(ge=0)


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
            raise _problem(file, number, 1, "cell", f"{row['cell']!r} is no cell of the sweep "
                           "(was the sweep file changed since?): resuming would mix two sweeps")
        rows.append(row)
    return rows


# --------------------------------------------------------------------------- learned.yaml


class _Move(BaseModel):
    model_config = ConfigDict(extra="allow", frozen=True, defer_build=True)
    move: Int = Field(ge=1)  # move 0 is the first's: `coefficients:`
    from_bar: Int = Field(ge=0)
    to_bar: Int = Field(ge=1)
    free_hand: Literal["left", "right"]
    gap: Finite
    rise: Finite
    success: bool
    coefficients: dict[str, Finite]


class _LearnedFile(BaseModel):
    """learned.yaml, or any YAML file with a ``coefficients:`` mapping (`brachi trial
    --coefficients`)."""

    model_config = ConfigDict(extra="allow", frozen=True, defer_build=True)
    coefficients: dict[str, Finite]
    moves: list[_Move] = []


@dataclass(frozen=True)
class Learned:
    """The coefficients of a learned.yaml and its later moves (each move's record, with its
    ``coefficients``)."""

    coefficients: dict[str, float]
    moves: list[dict[str, Any]]


def check_learned(doc: Document, tree: BehaviourTree) -> list[Problem]:
    """Every coefficient (the moves' too) is named by a behaviour of ``tree``, and timing
    coefficients are above 0 (Eq. 2); what is not a mapping or a number is left to the
    schema."""
    known = tree.coefficient_names()
    timing = timing_names(tree)
    data = doc.data if isinstance(doc.data, dict) else {}
    moves = data.get("moves") if isinstance(data.get("moves"), list) else []
    sections = [("coefficients", data.get("coefficients"))] + [
        (f"moves.{i}.coefficients", m.get("coefficients")) for i, m in enumerate(moves)
        if isinstance(m, dict)]
    problems = []
    for prefix, values in sections:
        for name, value in values.items() if isinstance(values, dict) else ():
            path = f"{prefix}.{name}"
            if name not in known:
                problems.append(doc.problem(path, f"no behaviour names coefficient '{name}'"
                                            + _hint(name, known), key=True))
            elif (name in timing and isinstance(value, int | float)
                  and not isinstance(value, bool)):
                low, high = timing_range(tree, name)
                if value <= 0:
                    problems.append(doc.problem(path, f"timing coefficient '{name}' must be "
                                                f"above 0 (Eq. 2), got {value:g}"))
                elif not low <= value <= high:
                    problems.append(doc.problem(
                        path, f"timing coefficient '{name}' {value:g} would move its onset past "
                        f"its window's margin, where Eq. 2 holds it (acting as "
                        f"{min(max(value, low), high):.4g}): give a value in "
                        f"[{low:.4g}, {high:.4g}]"))
    return problems


def load_learned(path: str | os.PathLike[str], tree: BehaviourTree) -> Learned:
    """learned.yaml (or a file like it) checked against ``tree``; ConfigError at the line of
    each bad value."""
    doc = load_yaml(path)
    problems = check_learned(doc, tree)
    try:
        spec = _validate(_LearnedFile, doc)
    except ConfigError as err:  # every problem at once, in the file's order
        problems = [*err.problems, *problems]
    if problems:
        once = {(p.line, p.col): p for p in reversed(problems)}
        raise ConfigError(sorted(once.values(), key=lambda p: (p.line, p.col)))
    moves = [{**m.model_dump(), "coefficients": dict(m.coefficients)} for m in spec.moves]
    return Learned({k: float(v) for k, v in spec.coefficients.items()}, moves)
