"""The environments' keyword arguments, checked in one place: `EnvOptions`.

    options = env_options({"control_hz": 50, "action_mode": "residual"})
    substeps = options.substeps(0.002)       # physics steps per action: 10

A name that is not an option, or a bad value, raises `brachi.config.ConfigError` with one
problem per bad argument, each naming the argument and what it accepts.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from brachi.config import ConfigError, Problem

__all__ = ["ACTION_MODES", "CONTROL_HZ", "ENGINES", "RESIDUAL_SCALE", "EnvOptions",
           "env_options"]

ACTION_MODES = ("setpoints", "residual")
ENGINES = ("c", "python")  # the step loop: mujoco.rollout in chunks; a Composer step a step
CONTROL_HZ = 50.0  # Hz: the Gymnasium environment's default control rate
RESIDUAL_SCALE = 0.2  # rad: a residual action of 1 moves a set-point this much
WHERE = "keyword arguments"  # what a Problem names as its "file"


@dataclass(frozen=True)
class EnvOptions:
    """control_hz: actions per second (None: one per physics step); action_mode: what an
    action is ("setpoints": the 20 servo set-points, rad; "residual": offsets in [-1, 1],
    times residual_scale rad, added to the behaviour tree's set-points at every physics
    step); engine: "c" (`brachi.envs.chunked`) or "python" (`brachi.load`'s Composer steps)."""

    control_hz: float | None = CONTROL_HZ
    action_mode: str = "setpoints"
    residual_scale: float = RESIDUAL_SCALE
    engine: str = "c"

    @property
    def residual(self) -> bool:
        return self.action_mode == "residual"

    def substeps(self, timestep: float) -> int:
        """Physics steps (of `timestep` s) per action; ConfigError unless control_hz divides
        the physics rate."""
        if self.control_hz is None:
            return 1
        steps = 1.0 / (self.control_hz * timestep)
        k = round(steps)
        if k < 1 or abs(steps - k) > 1e-9 * steps:
            rate = 1.0 / timestep
            some = [f"{rate / n:g}" for n in range(1, 101)
                    if abs(rate / n - round(rate / n)) < 1e-9]
            raise _error("control_hz", f"{self.control_hz:g} Hz is not the physics rate "
                         f"({rate:g} Hz, trial.timestep {timestep:g} s) over a whole number "
                         f"of steps: give one of {', '.join(some[:12])}, ... or None")
        return k


def env_options(given: Mapping[str, Any], control_hz: float | None = CONTROL_HZ,
                allowed: tuple[str, ...] = ("control_hz", "action_mode", "residual_scale",
                                            "engine")) -> EnvOptions:
    """`given` (name -> value) as checked options, the rest at their defaults (control_hz's
    given here); ConfigError listing every unknown name and bad value."""
    problems = [Problem(WHERE, 0, 0, name, f"unknown argument: expected one of "
                        f"{', '.join(allowed)}") for name in given if name not in allowed]
    values = {"control_hz": control_hz, **given}
    hz = values.get("control_hz")
    if hz is not None and not (_number(hz) and math.isfinite(hz) and hz > 0):
        problems.append(Problem(WHERE, 0, 0, "control_hz",
                                f"must be a number of Hz above 0, or None; got {hz!r}"))
    for name, choices in (("action_mode", ACTION_MODES), ("engine", ENGINES)):
        if name in values and values[name] not in choices:
            problems.append(Problem(WHERE, 0, 0, name, f"must be one of "
                                    f"{', '.join(map(repr, choices))}; got {values[name]!r}"))
    scale = values.get("residual_scale", RESIDUAL_SCALE)
    if not (_number(scale) and math.isfinite(scale) and scale > 0):
        problems.append(Problem(WHERE, 0, 0, "residual_scale",
                                f"must be a number of rad above 0; got {scale!r}"))
    if problems:
        raise ConfigError(problems)
    if "control_hz" not in allowed:
        hz = control_hz
    return EnvOptions(control_hz=None if hz is None else float(hz),
                      action_mode=values.get("action_mode", "setpoints"),
                      residual_scale=float(scale), engine=values.get("engine", "c"))


def _number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _error(name: str, message: str) -> ConfigError:
    return ConfigError([Problem(WHERE, 0, 0, name, message)])
