"""One trial of a scenario, and what `brachi view` plays."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario
from brachi.engine.result import TrialResult
from brachi.engine.trial import TrialRunner
from brachi.runs import open_source
from brachi.runs.checks import load_learned

__all__ = ["read_coefficients", "trial_job", "view_source"]


def read_coefficients(path: Path | str, tree: BehaviourTree) -> dict[str, float]:
    """Coefficient name -> value from the ``coefficients:`` mapping of a YAML file (a
    learned.yaml, say), read as every command reads a learned.yaml
    (`brachi.runs.checks.load_learned`); ConfigError naming each bad entry."""
    if Path(path).is_dir():
        raise ConfigError([Problem(str(path), 1, 1, "", "a folder: give a YAML file with "
                                   f"`coefficients:`, such as {Path(path) / 'learned.yaml'}")])
    return load_learned(path, tree).coefficients


def trial_job(scenario: Path | str, overrides: Sequence[str] = (),
              coefficients: Path | str | None = None) -> tuple[Scenario, TrialResult]:
    """One trial of a scenario, with the coefficients of a YAML file's ``coefficients:``
    (a learned.yaml) or, without one, as the scenario sets them."""
    spec, tree = load_scenario(scenario, overrides)
    values = read_coefficients(coefficients, tree) if coefficients else None
    return spec, TrialRunner(spec, tree).run(values, seed=spec.seed)


def view_source(source: Path, overrides: Sequence[str] = ()) -> tuple[
        Scenario, BehaviourTree, dict[str, float] | None, str]:
    """What `brachi view` plays: a run folder's (or learned.yaml's) learned trial, or a
    scenario file's untuned one; the scenario, tree, coefficients and which trial it is."""
    source = Path(source)
    if source.is_dir() or source.name == "learned.yaml":
        folder, learned_file = open_source(source)
        scenario, tree, values, _ = folder.load(overrides, learned_file)
        return scenario, tree, values, "learned trial"
    scenario, tree = load_scenario(source, overrides)
    return scenario, tree, None, "untuned trial"
