"""Frozen pydantic models of brachi's YAML files, each from its module: the value types
(`brachi.config.types`), the behaviour tree (`.tree`), the ladder (`.ladder`), the
scenario (`.scenario`) and its targets over a move's geometry (`.targets`).

Units: seconds, metres, radians, kilograms, newtons. Every model forbids unknown keys and is
frozen; change one with ``model_copy(update=...)``.
"""

from brachi.config.ladder import GAP_RANGE, UNIFORM, BarSpec, LadderSpec
from brachi.config.scenario import (
    ContinuousSpec,
    GripSpec,
    IndexSpec,
    Learner,
    LearningSpec,
    RobotSpec,
    Scenario,
    TrackerSpec,
    TrialSpec,
)
from brachi.config.targets import TargetsSpec
from brachi.config.tree import Behaviour, BehaviourTree, Coordinator, Knot
from brachi.config.types import Finite, Int, Name, Strict

__all__ = [
    "GAP_RANGE", "UNIFORM", "BarSpec", "Behaviour", "BehaviourTree", "ContinuousSpec",
    "Coordinator", "Finite", "GripSpec", "IndexSpec", "Int", "Knot", "LadderSpec", "Learner",
    "LearningSpec", "Name", "RobotSpec", "Scenario", "Strict", "TargetsSpec", "TrackerSpec",
    "TrialSpec",
]
