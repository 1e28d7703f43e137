"""brachi's YAML files: models, the safe loader and the one error type for bad input."""

from brachi.config.errors import ConfigError, Problem
from brachi.config.extends import Origin
from brachi.config.loader import (
    Document,
    apply_overrides,
    load_behaviour,
    load_behaviour_with_origins,
    load_ladder,
    load_scenario,
    load_yaml,
    parse_yaml,
)
from brachi.config.models import *  # noqa: F403  (every model, by name)
from brachi.config.models import __all__ as _models

__all__ = [
    "ConfigError",
    "Document",
    "Origin",
    "Problem",
    "apply_overrides",
    "load_behaviour",
    "load_behaviour_with_origins",
    "load_ladder",
    "load_scenario",
    "load_yaml",
    "parse_yaml",
    *_models,
]
