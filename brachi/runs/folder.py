"""A run folder: reading and writing each of its files, and the one atomic writer.

A learn run writes into its folder::

    config.json            how the run was started (scenario file, overrides, learner, budget)
    resolved_config.json   the scenario and behaviour tree as the run used them
    trials.jsonl           a line per trial, flushed as it ends
    result.json            the run's outcome and every trial (``moves``: the later moves')
    learned.yaml           the learned coefficients (``moves:``: each later move's)
    states/                the first and final trial re-run for the report (states.json, *.npz)
    figures/, report.html, report.md   the report
    replay/                continuous locomotion with the learned coefficients: replay.json,
                           replay.gif, replay.mp4, strobe.png, strobe_times.txt

`RunFolder` (with `TrialLog` for trials.jsonl as it grows, and `brachi.runs.replay.
ReplayFolder` for replay/) is the only code that reads or writes these files; each file's
fields are its record's in `brachi.runs.records`. `write_atomic` is the one writer, which
makes sure a reader never sees half a file.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

import yaml

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario
from brachi.config.loader import SET, regroup_overrides
from brachi.runs.arrays import check_state_arrays, check_states, npz_bytes, read_arrays
from brachi.runs.atomic import write_atomic, write_json
from brachi.runs.checks import check_skills, load_learned, resolved_models
from brachi.runs.jsonfile import (
    json_problem,
    read_json,
    validate_json,
)
from brachi.runs.names import (
    FIGURE_DIR,
    HTML_FILE,
    LEARNED,
    MD_FILE,
    MOVES,
    REPLAY_DIR,
    RESOLVED,
    RESULT,
    SETTINGS,
    SKILLS,
    STATES,
    STATES_FILE,
    TRIALS,
)
from brachi.runs.records import (
    LearnedFile,
    MoveTrialRecord,
    ResolvedFile,
    ResultFile,
    SettingsFile,
    SkillsFile,
    StatesFile,
    config_doc,
)
from brachi.runs.replay import ReplayFolder
from brachi.runs.trials import MovesLog, TrialLog, read_trials

__all__ = ["RunFolder", "RunFolderError", "RunSettings", "TrialLog", "config_doc",
           "fresh_folder", "open_source", "write_atomic", "write_json"]


class RunFolderError(Exception):
    """A folder cannot serve as asked (not empty for a new run, ...); the message says why."""


def fresh_folder(out: Path | None, name: str, prefix: str = "") -> Path:
    """``out``, or a new ``runs/PREFIXNAME-TIME``; RunFolderError when it holds files."""
    if out is None:
        out = Path("runs") / f"{prefix}{name.replace(' ', '_')}-{datetime.now():%Y%m%d-%H%M%S}"
    if out.exists() and not out.is_dir():
        raise RunFolderError(f"{out}:1:1: '{out}' is a file: give a folder as --out")
    if out.exists() and any(out.iterdir()):
        raise RunFolderError(f"{out}:1:1: the run folder exists and is not empty; choose "
                             "another --out")
    return out


@dataclass(frozen=True)
class RunSettings:
    """How a learn run was started (config.json): what `brachi learn --resume` needs to
    start it again."""

    scenario_file: str
    overrides: list[str]
    learner: str | None = None  # None: the scenario's learning.learner
    max_trials: int | None = None  # None: the default budget
    report: bool = True  # the run ends with its report
    skills: tuple[str, ...] = ()  # run folders whose skills the moves start from (`--skills`)
    ladder_file: str | None = None  # the ladder it learns in place (--ladder)

    def load(self, overrides: Sequence[str], path: Path) -> tuple[Scenario, BehaviourTree]:
        """The run's scenario and tree, plus `overrides`; a bad override of the run's own is
        blamed on its config.json (`path`), one of `overrides` on --set."""
        if not os.path.isfile(self.scenario_file):
            raise ConfigError([json_problem(str(path), "scenario_file", f"no such file "
                                            f"{self.scenario_file!r}: the scenario the run "
                                            "was started with is gone (moved?)")])
        if self.ladder_file is not None and not os.path.isfile(self.ladder_file):
            raise ConfigError([json_problem(str(path), "ladder_file", f"no such file "
                                            f"{self.ladder_file!r}: the ladder the run was "
                                            "started on is gone (moved?)")])
        try:
            return load_scenario(self.scenario_file, [*self.overrides, *overrides],
                                 replaceable=len(self.overrides), ladder=self.ladder_file)
        except ConfigError as err:
            raise regroup_overrides(err, [(str(path), len(self.overrides), False),
                                          (SET, len(overrides), False)]) from None


def _not_found(path: Path, what: str = "give a run folder written by `brachi learn`") -> \
        ConfigError:
    return ConfigError([Problem(str(path), 1, 1, "", f"not found: {what}")])


class RunFolder:
    """One run folder: its paths, and reading and writing each of its files."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    # ---------------------------------------------------------------- config.json

    def write_settings(self, scenario_file: Path, overrides: Sequence[str],
                       learner: str | None = None, max_trials: int | None = None,
                       report: bool = True, skills: Sequence[Path] = (),
                       ladder_file: Path | None = None) -> None:
        """config.json: the scenario file (absolute), every --set the run applied, the learner
        and the trial budget when given, whether the run ends with its report, the run
        folders whose skills it starts from (absolute), and the ladder file (absolute) it
        learns in place on, when given."""
        self.path.mkdir(parents=True, exist_ok=True)
        doc = SettingsFile(scenario_file=str(Path(scenario_file).resolve()),
                           overrides=list(overrides), learner=learner, max_trials=max_trials,
                           report=report, skills=[str(Path(s).resolve()) for s in skills],
                           ladder_file=None if ladder_file is None else
                           str(Path(ladder_file).resolve()))
        write_json(self / SETTINGS, doc.model_dump(exclude_none=True))

    def read_settings(self) -> RunSettings:
        """config.json; ConfigError when it is missing or not one."""
        path = self / SETTINGS
        doc = validate_json(SettingsFile, read_json(path), str(path))
        return RunSettings(doc.scenario_file, list(doc.overrides), doc.learner, doc.max_trials,
                           doc.report, tuple(doc.skills), doc.ladder_file)

    # ---------------------------------------------------------------- resolved_config.json

    def write_resolved_config(self, scenario: Scenario, tree: BehaviourTree) -> Path:
        """resolved_config.json: the scenario and tree after every override."""
        self.path.mkdir(parents=True, exist_ok=True)
        path = self / RESOLVED
        write_json(path, config_doc(scenario, tree))
        return path

    def read_resolved_config(self, overrides: Sequence[str] = ()) -> tuple[
            Scenario, BehaviourTree]:
        """The scenario (with `overrides`, as --set) and tree of resolved_config.json, each
        validated and cross-checked as `brachi check` does a scenario file."""
        return resolved_models(self / RESOLVED, self.read_resolved_doc(), overrides)

    def read_resolved_doc(self) -> dict[str, Any]:
        """resolved_config.json as JSON data (a ``scenario`` and a ``behaviour`` mapping);
        ConfigError when it is missing or not one."""
        path = self / RESOLVED
        validate_json(ResolvedFile, data := read_json(path), str(path))
        return data

    # ---------------------------------------------------------------- trials.jsonl

    def trial_log(self, scenario: Scenario, tree: BehaviourTree) -> TrialLog:
        """trials.jsonl (and resolved_config.json) as a learn run of `scenario` writes them."""
        return TrialLog(self.path, scenario, tree, self.write_resolved_config)

    def read_trials(self) -> list[dict]:
        """The trials trials.jsonl holds (`brachi.runs.trials.read_trials`)."""
        return read_trials(self / TRIALS)

    def moves_log(self) -> MovesLog:
        """moves.jsonl as the later moves' learning writes it."""
        return MovesLog(self.path)

    def read_move_trials(self) -> list[dict]:
        """The later moves' trials moves.jsonl holds, in order (no file: none)."""
        return read_trials(self / MOVES, MoveTrialRecord)

    # ---------------------------------------------------------------- result and learned

    def write_result(self, doc: dict[str, Any]) -> None:
        """result.json: `doc`, a `ResultFile` record's data (`brachi.learning.session.
        result_record`), whole: written anew, never patched."""
        write_json(self / RESULT, doc)

    def read_result(self) -> dict[str, Any]:
        """result.json as JSON data; ConfigError when it is missing or not one (every field
        of `ResultFile`)."""
        path = self / RESULT
        validate_json(ResultFile, data := read_json(path), str(path))
        return data

    def write_learned(self, doc: dict[str, Any]) -> None:
        """learned.yaml: `doc`, a `LearnedFile` record's data, whole."""
        LearnedFile.model_validate(doc)
        write_atomic(self / LEARNED, yaml.safe_dump(doc, sort_keys=False))

    def write_skills(self, doc: dict[str, Any]) -> None:
        """skills.json: `doc`, a `SkillsFile` record's data, whole."""
        SkillsFile.model_validate(doc)
        write_json(self / SKILLS, doc)

    def read_skills(self) -> dict[str, Any]:
        """skills.json as JSON data: ConfigError when it is missing or not one, or when a
        skill's W is not a row per index and a column per coefficient (at its place)."""
        path = self / SKILLS
        if not path.is_file() and self.path.is_dir():
            raise _not_found(path, "a run folder of brachi learn writes its skills.json at "
                             "its end; this one has none (learned by an older brachi, or "
                             "cut short: `brachi learn --resume` finishes it)")
        validate_json(SkillsFile, data := read_json(path), str(path))
        check_skills(path, data)
        return data

    def load(self, overrides: Sequence[str] = (), learned_file: Path | None = None) -> tuple[
            Scenario, BehaviourTree, dict[str, float], list[dict[str, Any]]]:
        """The scenario as the run had it plus `overrides`, the learned coefficients, and the
        later moves learned (`moves:` of learned.yaml; each with `coefficients`, `success`,
        `gap`, `rise`, `free_hand`). `learned_file`: a learned.yaml to read instead of the
        folder's own."""
        learned_path = learned_file or self / LEARNED
        settings_path = self / SETTINGS
        if not settings_path.is_file() and (self / RESOLVED).is_file():
            settings_path = self / RESOLVED  # written by a learn alone: the resolved config
        for path in (learned_path, settings_path):
            if not path.is_file():
                raise _not_found(path, "give a run folder written by `brachi learn`, or its "
                                 "learned.yaml")
        def run_scenario(extra: Sequence[str]) -> tuple[Scenario, BehaviourTree]:
            if settings_path.name == SETTINGS:
                return self.read_settings().load(extra, settings_path)
            return self.read_resolved_config(extra)

        scenario, tree = run_scenario(overrides)
        own = run_scenario(())[0] if overrides else scenario  # what its moves were learned on
        learned = load_learned(learned_path, tree, own)
        return scenario, tree, learned.coefficients, learned.moves

    # ---------------------------------------------------------------- states/

    @property
    def states(self) -> Path:
        return self.path / STATES

    @property
    def states_file(self) -> Path:
        return self.states / STATES_FILE

    def write_states(self, info: dict[str, Any]) -> None:
        StatesFile.model_validate(info)
        write_json(self.states_file, info)

    def read_states(self) -> dict[str, Any]:
        """states/states.json as JSON data, its npz files checked (each array there, of its
        kind and shape); ConfigError when one is missing or not one."""
        validate_json(StatesFile, data := read_json(self.states_file), str(self.states_file))
        check_states(self.states_file, data)
        check_state_arrays(self.path, data)
        return data

    def write_arrays(self, name: str, **arrays: Any) -> str:
        """states/NAME.npz (compressed, in the order given); its path in the folder, as
        states.json names it."""
        self.states.mkdir(parents=True, exist_ok=True)
        write_atomic(self.states / f"{name}.npz", npz_bytes(**arrays))
        return f"{STATES}/{name}.npz"

    def read_arrays(self, file: str) -> dict[str, Any]:
        """The arrays of an npz file of the folder (`file` as states.json names it)."""
        return read_arrays(self / file)

    @contextmanager
    def unchanged_on_error(self, *names: str) -> Iterator[None]:
        """The folder's files or folders `names` put back as they were when the block raises
        (a report that fails half-way leaves neither new nor half-rewritten figures)."""
        with _kept(self.path, names):
            yield

    # ---------------------------------------------------------------- the report

    def write_figure(self, name: str, png: bytes) -> str:
        """figures/NAME.png (PNG bytes); its path in the folder."""
        (self / FIGURE_DIR).mkdir(exist_ok=True)
        file = f"{FIGURE_DIR}/{name}.png"
        write_atomic(self / file, png)
        return file

    def remove_figure(self, name: str) -> None:
        """figures/NAME.png gone, if it was there (a stale figure would contradict the page)."""
        (self / FIGURE_DIR / f"{name}.png").unlink(missing_ok=True)

    def write_report(self, html: str, markdown: str) -> tuple[Path, Path]:
        """report.html and report.md; their paths."""
        write_atomic(self / HTML_FILE, html)
        write_atomic(self / MD_FILE, markdown)
        return self / HTML_FILE, self / MD_FILE

    def replay(self, out: Path | None = None) -> ReplayFolder:
        """Where `brachi replay` writes: OUT, or the folder's replay/ when none is given."""
        return ReplayFolder(self / REPLAY_DIR if out is None else out)


@contextmanager
def _kept(folder: Path, names: Sequence[str]) -> Iterator[None]:
    """`RunFolder.unchanged_on_error`: copies of `names` in `folder` put back on an error."""
    keep = Path(tempfile.mkdtemp(prefix=".unchanged.", dir=folder))
    try:
        for name in names:
            if (folder / name).is_dir():
                shutil.copytree(folder / name, keep / name)
            elif (folder / name).exists():
                shutil.copy2(folder / name, keep / name)
        yield
    except BaseException:
        for name in names:
            if (folder / name).is_dir():
                shutil.rmtree(folder / name)
            else:
                (folder / name).unlink(missing_ok=True)
            if (keep / name).exists():
                os.replace(keep / name, folder / name)
        raise
    finally:
        shutil.rmtree(keep, ignore_errors=True)


def open_source(source: Path) -> tuple[RunFolder, Path | None]:
    """A run folder or its learned.yaml: the folder, and the learned.yaml when one was named."""
    source = Path(source)
    if source.is_dir():
        return RunFolder(source), None
    return RunFolder(source.parent), source
