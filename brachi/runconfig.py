"""What a run folder records of how it was made, so later commands can load it again."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import yaml

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario

CONFIG = "config.json"
LEARNED = "learned.yaml"


def save_run_config(run_dir: Path, scenario_file: Path, overrides: Sequence[str]) -> None:
    """config.json: the scenario file (absolute) and every --set the run applied."""
    run_dir.mkdir(parents=True, exist_ok=True)
    doc = {"scenario_file": str(Path(scenario_file).resolve()), "overrides": list(overrides)}
    (run_dir / CONFIG).write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")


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
