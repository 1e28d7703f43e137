"""The records of a run folder's files: the one list of each file's fields.

A file's writer lays its fields out in its record's order (`fields_of`) and checks them
against it; its reader validates it with the same record. A record keeps any other field it
holds as it is (``extra="allow"``).
"""

from __future__ import annotations

import hashlib
import json
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from brachi.config.models import BehaviourTree, Finite, Int, Scenario

__all__ = ["TRIAL_FIELDS", "LearnedFile", "LearnedMove", "MoveRecord", "MoveTrialRecord",
           "ResolvedFile", "ResultFile", "SettingsFile", "SituationRecord", "SkillRecord",
           "SkillsFile", "StatesFile", "SweepRow", "TrialFields", "TrialRecord",
           "canonical_json", "config_doc", "config_sha256", "fields_of", "fingerprint",
           "other_run", "trials_run"]


def config_doc(scenario: Scenario, tree: BehaviourTree) -> dict[str, Any]:
    """The resolved configuration (resolved_config.json's data): the scenario and the tree as
    JSON-ready data, which validate back into the models."""
    return {"scenario": scenario.model_dump(mode="json", by_alias=True),
            "behaviour": tree.model_dump(mode="json", by_alias=True)}


def canonical_json(doc: Any) -> str:
    """Sorted keys, no whitespace, no NaN: one text for one value."""
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False)


def config_sha256(doc: dict[str, Any]) -> str:
    """Hex sha256 of the canonical JSON of a `config_doc`."""
    return hashlib.sha256(canonical_json(doc).encode("utf-8")).hexdigest()


def fingerprint(scenario: Scenario, tree: BehaviourTree) -> str:
    """A run's configuration in a word, stamped on every record the run writes: the
    scenario's name and the first 16 hex digits of `config_sha256` of the resolved scenario
    and tree ("overhand/1f0c..."). Two runs share it exactly when they ran the same
    configuration (a uniform ladder and the same bars given one by one are one ladder)."""
    scenario = scenario.model_copy(update={"ladder": scenario.ladder.expanded()})
    return f"{scenario.name}/{config_sha256(config_doc(scenario, tree))[:16]}"


def other_run(what: str, theirs: object, mine: str) -> str:
    """Why a record with fingerprint `theirs` is not this run's (`mine`), in words that say
    what differs: another scenario, or another configuration of the same one."""
    if not isinstance(theirs, str) or "/" not in theirs:
        return (f"{what} has no run's fingerprint ({theirs!r}): it is no record of this run "
                f"({mine})")
    name, mine_name = theirs.rpartition("/")[0], mine.rpartition("/")[0]
    if name != mine_name:
        return (f"{what} was recorded by a run of scenario '{name}' ({theirs}), not of this "
                f"run's '{mine_name}' ({mine}): the files are not one run's")
    return (f"{what} was recorded by another configuration of scenario '{name}' ({theirs}, "
            f"this run's {mine}): a setting, the behaviour tree or brachi's defaults differ; "
            "the files are not one run's")


class Open(BaseModel):
    """A record: the fields readers rely on are checked; the others are kept as they are."""

    model_config = ConfigDict(extra="allow", strict=True, defer_build=True)


class SettingsFile(BaseModel):
    """config.json: how a learn run was started."""

    model_config = ConfigDict(extra="forbid", strict=True, defer_build=True)
    scenario_file: str
    overrides: list[str]
    learner: str | None = None
    max_trials: int | None = Field(default=None, ge=1)
    report: bool = True  # whether the run ends with its report (false: --no-report)
    skills: list[str] = []  # the run folders whose skills.json the run starts its moves from
    ladder_file: str | None = None  # learned in place on this file's ladder (--ladder)


class ResolvedFile(Open):
    """resolved_config.json: the scenario and the behaviour tree as the run used them."""

    scenario: dict[str, Any]
    behaviour: dict[str, Any]


Number = float | None  # NaN and null are how a trial that failed records some numbers


class TrialFields(Open):
    """What one trial did, as its record keeps it (`brachi.engine.result.TrialResult` has
    these fields, by these names but `errors` for ``error``, and its histories). Times in
    s, lengths in m, angles in rad, forces in N, work in J, torques in N m."""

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
    closest_approach: Number
    approach_speed: Number
    approach_misalignment: Number
    catch_work: Number
    catch_peak_force: Number
    peak_joint_speed: dict[str, Number]
    peak_torque: dict[str, Number]
    failure: str | None


class TrialRecord(TrialFields):
    """A line of trials.jsonl, an entry of result.json's ``trials`` (and of a later move's):
    the trial's place in the run (written first), then its `TrialFields`. What resuming
    feeds back."""

    index: int = Field(ge=0)
    step: int = Field(ge=0)
    role: str
    fingerprint: str  # the run's configuration (`fingerprint`)


class MoveTrialRecord(TrialRecord):
    """A line of moves.jsonl: a trial of a later move (`move`, from 1) in one of its learning's
    attempts (`attempt`, from 1; `index`: the trial's number in that attempt)."""

    move: int = Field(ge=1)
    attempt: int = Field(ge=1)


TRIAL_FIELDS = tuple(TrialFields.model_fields)
"""The fields of a trial's record after its place (index, step, role), in record order."""


class SituationRecord(BaseModel):
    """A move's situation (`brachi.engine.situation.Situation`): the gap and rise it crossed
    (m), its hand, and the swing's state at its start (the features' names -> values; none
    from rest)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, defer_build=True)
    gap: Finite
    rise: Finite
    hand: Literal["left", "right"]
    state: dict[Literal["cog_y", "cog_z", "cog_vy", "cog_vz", "hip", "hip_v"], Finite]


class SkillRecord(BaseModel):
    """A skill of skills.json: a learned move's situation, its learned coefficients (by name,
    in the order learned), the indices it was learned to, W (a row per index, a column per
    coefficient: index units per unit of coefficient) and where it was learned (`source`:
    "move K" of the run folder, which names no path, so a folder reads the same anywhere)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, defer_build=True)
    kind: Literal["first", "later"]
    situation: SituationRecord
    coefficients: dict[str, Finite] = Field(min_length=1)
    indices: list[str] = Field(min_length=1)
    W: list[list[Finite]] | None  # none when the move's trials measured none
    source: str


class SkillsFile(BaseModel):
    """skills.json: the skills a learn run's moves give (`brachi.learning.skills`)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, defer_build=True)
    fingerprint: str
    skills: list[SkillRecord]


class MoveRecord(Open):
    """An entry of result.json's ``moves``: a later move, as `brachi.learning.moves` learned
    it (what the output, the report's table and its figure show)."""

    move: int = Field(ge=1)
    from_bar: int = Field(ge=0)
    to_bar: int = Field(ge=1)
    free_hand: Literal["left", "right"]
    gap: float
    rise: float
    targets: dict[str, float] | None = None  # the move's p*, for its gap and rise
    success: bool
    message: str
    start_from: int = Field(ge=0)
    start_why: str
    attempts: int = Field(ge=1)
    reused: bool
    learner: str
    steps: int = Field(ge=0)
    n_trials: int = Field(ge=0)
    # trials run for the move that `trials` does not hold: its tries from other starts and
    # the move before's learnings again a backtrack ran and did not keep
    backtrack_trials: int = Field(default=0, ge=0)
    coefficients: dict[str, float]
    cost: list[Number]
    catch_time: Number
    bar_to_bar: Number
    catch_trial: int | None
    catch_cost: Number
    within_tolerance: bool
    outside_tolerance: list[str]
    notes: list[str]
    rail_events: int = Field(ge=0)
    trials: list[TrialRecord]
    situation: SituationRecord | None = None  # where it started, as measured (none: not kept)
    prediction: dict[str, Any] | None = None  # the skills' (`brachi.learning.skills`), if any
    # a held move's pace and energy (brachi.learning.move_trials.PACE; none when not held)
    catch_to_catch: Number = None  # s
    speed: Number = None  # m/s along the ladder
    positive_work: Number = None  # J, the servos'
    cost_of_transport: Number = None  # J/(kg m)
    peak_joint_speed: dict[str, Number] | None = None  # rad/s, by joint


class ResultFile(Open):
    """result.json: the outcome of a learn run (`brachi.learning.session.result_record`),
    with every trial, and ``moves`` when the run learned later moves."""

    scenario: str
    fingerprint: str  # the run's configuration (`fingerprint`)
    learner: str
    success: bool
    message: str
    notes: list[str]
    rail_events: int = Field(ge=0)
    steps: int = Field(ge=0)
    n_trials: int = Field(ge=0)
    first_success: int | None
    coefficients: dict[str, float]
    caught: bool
    held: bool
    bar_to_bar: Number
    seed: int = Field(ge=0)
    targets: dict[str, float] | None = None  # the first move's p*, for its gap and rise
    meta: dict[str, Any] | None = None
    wall_time: Number
    situation: SituationRecord | None = None  # the first move's, from rest (none: not kept)
    prediction: dict[str, Any] | None = None  # the skills' for the first move, if any
    trials: list[TrialRecord]
    moves: list[MoveRecord] | None = None


class _Saved(Open):
    file: str  # in the run folder, e.g. states/first.npz


class _StateTrial(_Saved):
    index: int = Field(ge=0)
    step: int = Field(ge=0)
    exact: bool
    differences: dict[str, Any]


class _StateTrials(Open):
    first: _StateTrial
    final: _StateTrial


class StatesFile(Open):
    """states/states.json: the trials re-run for the report and their arrays' files."""

    trials: _StateTrials
    skipped: dict[str, str]
    strobe: _Saved | None = None
    free_hand: str  # the free hand's marker, a name of the trials' track_names
    learned_joints: dict[str, list[str]]  # joint -> ['coordinator/behaviour', ...]


class SweepRow(Open):
    """A line of a sweep's sweep.jsonl: one finished cell."""

    cell: str
    success: bool
    trials: int = Field(ge=0)


class LearnedMove(BaseModel):
    """A later move of learned.yaml: its bars, hand, outcome and coefficients (learned or
    not: `success` and `within_tolerance` say which)."""

    model_config = ConfigDict(extra="allow", frozen=True, strict=True, defer_build=True)
    move: Int = Field(ge=1)  # move 0 is the first's: `coefficients:`
    from_bar: Int = Field(ge=0)
    to_bar: Int = Field(ge=1)
    free_hand: Literal["left", "right"]
    gap: Finite
    rise: Finite
    success: bool
    within_tolerance: bool
    coefficients: dict[str, Finite]


class LearnedFile(BaseModel):
    """learned.yaml (`brachi.learning.session.learned_record`: the scenario's name, whether
    it was learned, the coefficients, the later moves), or any YAML file with a
    ``coefficients:`` mapping (`brachi trial --coefficients`): a file without `moves` has no
    later move."""

    model_config = ConfigDict(extra="allow", frozen=True, strict=True, defer_build=True)
    scenario: str | None = None
    fingerprint: str | None = None  # the run's configuration, in a run folder's learned.yaml
    success: bool | None = None
    coefficients: dict[str, Finite]
    moves: list[LearnedMove] = []


def trials_run(move: dict[str, Any]) -> int:
    """Every trial run for a later move (`MoveRecord`): its own and its backtracks'."""
    return int(move["n_trials"]) + int(move.get("backtrack_trials", 0))


def fields_of(record: type[BaseModel], values: dict[str, Any]) -> dict[str, Any]:
    """`values` laid out in `record`'s field order (those it has; any others after them, as
    given), checked against it: the data a writer writes as it is, numbers unconverted.
    Raises pydantic's ValidationError for values the record refuses."""
    doc = {name: values[name] for name in record.model_fields if name in values}
    doc.update((k, v) for k, v in values.items() if k not in doc)
    record.model_validate(doc)
    return doc
