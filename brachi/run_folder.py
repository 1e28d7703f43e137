"""What a run folder records of how it was made, so later commands can load it again."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import yaml

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario

CONFIG = "config.json"
LEARNED = "learned.yaml"


@dataclass(frozen=True)
class RunConfig:
    """How a learn run was started: what `brachi learn --resume` needs to start it again."""

    scenario_file: str
    overrides: list[str]
    learner: str | None = None  # None: the scenario's learning.learner
    max_trials: int | None = None  # None: the default budget


def save_run_config(run_dir: Path, scenario_file: Path, overrides: Sequence[str],
                    learner: str | None = None, max_trials: int | None = None) -> None:
    """config.json: the scenario file (absolute), every --set the run applied and, when
    given, the learner and the trial budget; written atomically."""
    run_dir.mkdir(parents=True, exist_ok=True)
    doc = {"scenario_file": str(Path(scenario_file).resolve()), "overrides": list(overrides)}
    if learner is not None:
        doc["learner"] = learner
    if max_trials is not None:
        doc["max_trials"] = max_trials
    tmp = run_dir / f".{CONFIG}.tmp"
    tmp.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    os.replace(tmp, run_dir / CONFIG)


def load_run_config(run_dir: Path) -> RunConfig:
    """RUN_DIR/config.json as saved by `save_run_config`; ConfigError when it is missing or
    not one."""
    path = Path(run_dir) / CONFIG
    if not path.is_file():
        raise ConfigError([Problem(str(path), 1, 1, "", "not found: give a run folder "
                                   "written by `brachi learn`")])
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as err:
        raise ConfigError([Problem(str(path), err.lineno, err.colno, "",
                                   f"not JSON: {err.msg}")]) from None
    ok = (isinstance(doc, dict) and isinstance(doc.get("scenario_file"), str)
          and isinstance(doc.get("overrides"), list)
          and all(isinstance(o, str) for o in doc["overrides"])
          and (doc.get("learner") is None or isinstance(doc["learner"], str))
          and (doc.get("max_trials") is None or type(doc["max_trials"]) is int))
    if not ok:
        raise ConfigError([Problem(str(path), 1, 1, "", "not a run's config.json: needs "
                                   "scenario_file, overrides, optional learner and "
                                   "max_trials")])
    return RunConfig(doc["scenario_file"], list(doc["overrides"]), doc.get("learner"),
                     doc.get("max_trials"))


def check_same_config(run_dir: Path, scenario: Scenario, tree: BehaviourTree) -> None:
    """ConfigError when RUN_DIR/resolved_config.json (the scenario and tree the run started
    with) differs from `scenario` and `tree`; nothing when the run has none."""
    from brachi.report.meta import config_doc
    from brachi.report.run_folder import CONFIG_FILE

    path = Path(run_dir) / CONFIG_FILE
    if not path.is_file():
        return
    saved = json.loads(path.read_text(encoding="utf-8"))
    now = json.loads(json.dumps(config_doc(scenario, tree)))
    changed = [key for key in ("scenario", "behaviour") if saved.get(key) != now[key]]
    if changed:
        raise ConfigError([Problem(str(path), 1, 1, "", f"the {' and the '.join(changed)} "
                                   "changed since the run started (a YAML file it reads was "
                                   "edited?): resuming would mix two set-ups")])


def load_run(source: Path, overrides: Sequence[str] = ()) -> tuple[
        Scenario, BehaviourTree, dict[str, float], dict[str, float] | None]:
    """A run folder (or its learned.yaml): the scenario as the run had it plus `overrides`,
    the learned coefficients, and the periodic move's coefficients when they were learned."""
    source = Path(source)
    run_dir = source if source.is_dir() else source.parent
    learned_path = source / LEARNED if source.is_dir() else source
    config_path = run_dir / CONFIG
    for path in (learned_path, config_path):
        if not path.is_file():
            raise ConfigError([Problem(str(path), 1, 1, "", "not found: give a run folder "
                                       "written by `brachi learn`, or its learned.yaml")])
    config = json.loads(config_path.read_text(encoding="utf-8"))
    scenario, tree = load_scenario(config["scenario_file"], [*config["overrides"], *overrides])
    learned = yaml.safe_load(learned_path.read_text(encoding="utf-8")) or {}
    coefficients = learned.get("coefficients")
    if not isinstance(coefficients, dict):
        raise ConfigError([Problem(str(learned_path), 1, 1, "coefficients",
                                   "a learned.yaml needs a `coefficients:` mapping")])
    periodic = learned.get("periodic")
    return scenario, tree, {k: float(v) for k, v in coefficients.items()}, (
        {k: float(v) for k, v in periodic.items()} if isinstance(periodic, dict) else None)


def resume_run(run_dir: Path) -> tuple[Scenario, BehaviourTree, RunConfig, list[dict]]:
    """What `brachi learn --resume RUN_DIR` continues: the scenario and tree as the run
    loaded them (checked against its resolved_config.json), its config, and the trials its
    trials.jsonl recorded. ConfigError when any of it cannot be read or does not agree."""
    from brachi.learning.session import recorded_trials

    config = load_run_config(run_dir)
    scenario, tree = load_scenario(config.scenario_file, config.overrides)
    check_same_config(run_dir, scenario, tree)
    return scenario, tree, config, recorded_trials(run_dir)
