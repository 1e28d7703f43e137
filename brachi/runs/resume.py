"""What a run folder holds when its run is continued: the run's own files only (its
configuration unchanged, every record stamped with its fingerprint), nothing half-made."""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario
from brachi.runs.folder import RunFolder, RunSettings
from brachi.runs.jsonfile import json_problem
from brachi.runs.names import MOVES, RESOLVED, RESULT, SETTINGS, TRIALS
from brachi.runs.records import config_doc, fingerprint, other_run

__all__ = ["Resumed", "check_fingerprint", "check_same_config", "clear_leftovers",
           "resume_run"]


def check_same_config(folder: RunFolder, scenario: Scenario, tree: BehaviourTree) -> None:
    """ConfigError when resolved_config.json (the scenario and tree the run started with)
    differs from `scenario` and `tree`; nothing when the run has none."""
    path = folder / RESOLVED
    if not path.is_file():
        return
    saved = folder.read_resolved_doc()
    now = json.loads(json.dumps(config_doc(scenario, tree)))
    changed = [key for key in ("scenario", "behaviour") if saved.get(key) != now[key]]
    if changed:
        raise ConfigError([Problem(str(path), 1, 1, "", f"the {' and the '.join(changed)} "
                                   "changed since the run started (a YAML file it reads "
                                   "was edited?): resuming would mix two set-ups")])


def check_fingerprint(folder: RunFolder, stamp: str) -> None:
    """ConfigError when result.json is another run's than the one of fingerprint
    `stamp`."""
    theirs = folder.read_result()["fingerprint"]
    if theirs != stamp:
        raise ConfigError([json_problem(str(folder / RESULT), "fingerprint",
                                        other_run("result.json", theirs, stamp))])


def clear_leftovers(folder: RunFolder) -> list[Path]:
    """Remove what a killed run may have left half-made, and only that: an atomic write's
    temporary file (``.NAME.tmp``) and a report's copies kept to restore on an error
    (``.unchanged.*``); the paths removed."""
    gone = [p for p in folder.path.rglob(".*.tmp") if p.is_file()]
    gone += [p for p in folder.path.glob(".unchanged.*") if p.is_dir()]
    for path in gone:
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    return gone


@dataclass(frozen=True)
class Resumed:
    """What `brachi learn --resume RUN_DIR` continues (`resume_run`): the scenario and tree
    as the run loaded them, its settings, the trials trials.jsonl and moves.jsonl recorded,
    and its fingerprint."""

    scenario: Scenario
    tree: BehaviourTree
    settings: RunSettings
    trials: list[dict]
    moves: list[dict]
    fingerprint: str


def resume_run(run_dir: Path) -> Resumed:
    """What `brachi learn --resume RUN_DIR` continues. ConfigError when any of it cannot be
    read or does not agree: the scenario and tree against resolved_config.json, and every
    record (trials.jsonl's and moves.jsonl's lines, result.json) against the run's
    fingerprint, at the first that is another run's."""
    folder = RunFolder(run_dir)
    settings = folder.read_settings()
    scenario, tree = settings.load((), folder / SETTINGS)
    check_same_config(folder, scenario, tree)
    stamp = fingerprint(scenario, tree)
    trials, moves = folder.read_trials(), folder.read_move_trials()
    for name, entries in ((TRIALS, trials), (MOVES, moves)):
        for line, entry in enumerate(entries, start=1):
            if entry["fingerprint"] != stamp:
                what = (f"trial {entry['index']}" if name == TRIALS else
                        f"move {entry['move']}'s trial {entry['index']}")
                raise ConfigError([Problem(str(folder / name), line, 1, "fingerprint",
                                           other_run(what, entry["fingerprint"], stamp))])
    if (folder / RESULT).is_file():
        check_fingerprint(folder, stamp)
    return Resumed(scenario, tree, settings, trials, moves, stamp)
