"""Which of brachi's YAML files a file is: sweep, ladder, scenario or behaviour."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from brachi.config.errors import ConfigError
from brachi.config.loader import load_behaviour, load_ladder, load_scenario, load_yaml
from brachi.config.models import BehaviourTree, Scenario
from brachi.config.sweep import load_sweep

__all__ = ["check_file", "load_any"]


def load_any(path: Path | str) -> tuple[Scenario | None, BehaviourTree]:
    """A scenario file (it has a 'behaviour:' key) with its tree, or a behaviour file."""
    doc = load_yaml(path)
    data = doc.data
    if isinstance(data, Mapping) and "axes" in data:
        raise ConfigError([doc.problem("axes", "a sweep file: give a behaviour file or a "
                                       "scenario file (its `scenario:` names one)", key=True)])
    if isinstance(data, Mapping) and "behaviour" in data:
        return load_scenario(path)
    return None, load_behaviour(path)


def check_file(path: Path | str) -> str:
    """Validate any of brachi's YAML files and say which kind it is: a sweep file (it has
    'axes:'; checked with its base scenario), a ladder file ('ladder:' alone, for `brachi
    replay --ladder`), a scenario file ('behaviour:') or a behaviour file. ConfigError with
    every problem."""
    data = load_yaml(path).data
    if isinstance(data, Mapping) and "axes" in data:
        load_sweep(path)
        return "sweep"
    if isinstance(data, Mapping) and set(data) <= {"ladder", "$schema", "description"} \
            and "ladder" in data:
        load_ladder(path)
        return "ladder"
    scenario, _ = load_any(path)
    return "behaviour" if scenario is None else "scenario"
