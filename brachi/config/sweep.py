"""Sweep files: a base scenario, axes of `--set` overrides, learners and seeds."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from brachi.config.errors import ConfigError, Problem
from brachi.config.learners import LEARNERS
from brachi.config.loader import (
    SET,
    Scenario,
    apply_overrides,
    check_scenario,
    load_scenario,
    validate_model,
)
from brachi.config.yamldoc import Document, load_yaml

MAX_CELLS = 10_000  # learn runs of a sweep at most: more would take weeks, or hang expanding

Scalar = float | int | str | bool


class Range(BaseModel):
    """`num` evenly spaced values from `start` to `stop`, both included."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    start: Annotated[float, Field(allow_inf_nan=False, description="first value")]
    stop: Annotated[float, Field(allow_inf_nan=False, description="last value")]
    num: Annotated[int, Field(ge=1, le=100, description="number of values")]

    @model_validator(mode="after")
    def _one_value(self) -> Range:
        if self.num == 1 and self.start != self.stop:
            raise ValueError(f"num: 1 value is start ({self.start:g}) alone: stop "
                             f"({self.stop:g}) would be ignored; give num >= 2, or a list")
        return self

    def values(self) -> list[float]:
        return [round(float(v), 12) for v in np.linspace(self.start, self.stop, self.num)]


class SweepSpec(BaseModel):
    """A sweep: every combination of axis values x learner x seed is one learn run (a cell)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: Annotated[str, Field(min_length=1, description="name of the sweep")]
    description: str = ""
    scenario: Annotated[str, Field(description="base scenario file, relative to this file")]
    axes: Annotated[dict[str, list[Scalar] | Range], Field(
        min_length=1, description="dotted scenario key -> values (a list, or start/stop/num)")]
    learners: Annotated[list[str], Field(
        default_factory=lambda: ["newton"], min_length=1, description="learner names")]
    seeds: Annotated[int, Field(default=1, ge=1, le=1000, description="repeats of every cell")]
    seed: Annotated[int, Field(default=0, ge=0, description="drives every cell's own seed")]

    @model_validator(mode="after")
    def _non_empty(self) -> SweepSpec:
        for key, values in self.axes.items():
            if isinstance(values, list) and not values:
                raise ValueError(f"axes.{key}: an axis needs at least one value")
        return self

    def count(self) -> int:
        """The cells, without making them: axis lengths x learners x seeds."""
        sizes = [v.num if isinstance(v, Range) else len(v) for v in self.axes.values()]
        return math.prod(sizes) * len(self.learners) * self.seeds

    def axis_values(self) -> dict[str, list[Scalar]]:
        return {k: (v.values() if isinstance(v, Range) else list(v)) for k, v in self.axes.items()}


@dataclass(frozen=True)
class Cell:
    """One learn run of a sweep. `id` is stable across runs of the same sweep file."""

    index: int
    overrides: tuple[tuple[str, Scalar], ...]
    learner: str
    repeat: int
    seed: int

    @property
    def id(self) -> str:
        parts = [f"{k}={v}" for k, v in self.overrides]
        return ";".join([*parts, f"learner={self.learner}", f"repeat={self.repeat}"])

    def set_values(self) -> list[str]:
        return [f"{k}={_text(v)}" for k, v in self.overrides] + [f"seed={self.seed}"]


def _text(value: Scalar) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def cell_seed(sweep_seed: int, index: int) -> int:
    """Cell `index`'s own seed (the scenario seed of its learn run)."""
    return int(np.random.SeedSequence([sweep_seed, index]).generate_state(1)[0] % 2**31)


def cells(spec: SweepSpec) -> list[Cell]:
    """Every cell, in a fixed order: axes (file order, first slowest), learner, repeat."""
    if spec.count() > MAX_CELLS:
        raise ValueError(f"{spec.count()} cells is more than {MAX_CELLS}")
    axes = spec.axis_values()
    out = []
    combos = itertools.product(*axes.values(), spec.learners, range(spec.seeds))
    for index, combo in enumerate(combos):
        *values, learner, repeat = combo
        out.append(Cell(index, tuple(zip(axes, values, strict=True)), learner, repeat,
                        cell_seed(spec.seed, index)))
    return out


def load_sweep(path: str | Path) -> tuple[SweepSpec, Path]:
    """The sweep file and its base scenario's path. Each axis key and value is checked
    against the scenario now, so a bad axis is reported at its line in the sweep file."""
    doc = load_yaml(path)
    if isinstance(doc.data, dict) and "axes" not in doc.data and "behaviour" in doc.data:
        raise ConfigError([doc.problem("behaviour", "a scenario file, not a sweep file (a "
                                       "sweep has `axes:` and names its base `scenario:`)",
                                       key=True)])
    spec = validate_model(SweepSpec, doc)  # each problem at its value, as in a scenario file
    base = (Path(path).parent / spec.scenario)
    problems = []
    for i, learner in enumerate(spec.learners):
        if learner not in LEARNERS:
            problems.append(doc.problem(f"learners.{i}", f"unknown learner {learner!r}; "
                                        f"known: {', '.join(LEARNERS)}"))
    if spec.count() > MAX_CELLS:
        sizes = " x ".join(str(v.num if isinstance(v, Range) else len(v))
                           for v in spec.axes.values())
        problems.append(doc.problem("axes", f"{spec.count():,} cells ({sizes} axis values x "
                                    f"{len(spec.learners)} learners x {spec.seeds} seeds) "
                                    f"is more than {MAX_CELLS:,}: a sweep is one learn run a "
                                    "cell", key=True))
    if "seed" in spec.axes:
        problems.append(doc.problem("axes.seed", "each cell's seed is drawn from the sweep's "
                                    "`seed:` (`seeds:` repeats every cell): an axis on the seed "
                                    "would be overridden", key=True))
    if "learning.learner" in spec.axes:
        problems.append(doc.problem("axes.learning.learner", "each cell's learner is one of "
                                    "the sweep's `learners:`: an axis on the learner would be "
                                    "overridden; list them there", key=True))
    for i, learner in enumerate(spec.learners):
        if learner in spec.learners[:i]:
            problems.append(doc.problem(f"learners.{i}", f"learner {learner!r} is listed "
                                        "twice: its cells would be the same cells"))
    for key, values in spec.axes.items():
        for j, value in enumerate(values if isinstance(values, list) else []):
            if any(type(v) is type(value) and v == value for v in values[:j]):
                problems.append(doc.problem(f"axes.{key}.{j}", f"value {_text(value)} is "
                                            "listed twice: its cells would be the same cells "
                                            "(`seeds:` repeats every cell)"))
    if not base.is_file():
        problems.append(doc.problem("scenario", f"no scenario file {str(base)!r}"))
    if problems:
        raise ConfigError(sorted(problems, key=lambda p: (p.line, p.col)))
    _, tree = load_scenario(base)  # the base's own errors, at its lines, not as an axis's
    _check_axes(doc, spec, base)
    _check_cells(doc, spec, base, tree)
    return spec, base


def _check_axes(doc: Document, spec: SweepSpec, base: Path) -> None:
    """Each axis value set on the base scenario alone: ConfigError at the axis (its key or
    its value) with the scenario's first problem, one per axis."""
    problems = []
    for key, values in spec.axis_values().items():
        for j, value in enumerate(values):
            try:
                load_scenario(base, [f"{key}={_text(value)}"])
            except ConfigError as err:
                message = err.problems[0].message
                if err.problems[0].col <= len(key) + 1:  # the key, not the value
                    problems.append(doc.problem(f"axes.{key}", message, key=True))
                elif isinstance(spec.axes[key], list):
                    problems.append(doc.problem(f"axes.{key}.{j}", message))
                else:
                    problems.append(doc.problem(f"axes.{key}", message))
                break
    if problems:
        raise ConfigError(problems)


def _check_cells(doc: Document, spec: SweepSpec, base: Path, tree) -> None:
    """Every combination of axis values validated as a whole scenario before any cell runs:
    axes each valid alone may not be together. The first cell that fails, at the axis whose
    value broke it (or at `axes` when the base file's own value did)."""
    keys, base_doc = list(spec.axes), load_yaml(base)
    for combo in itertools.product(*spec.axis_values().values()):
        overrides = [f"{k}={_text(v)}" for k, v in zip(keys, combo, strict=True)]
        try:
            if "behaviour" in spec.axes:
                load_scenario(base, overrides)
            else:
                cell = apply_overrides(base_doc, overrides)
                problems = check_scenario(validate_model(Scenario, cell), cell, tree)
                if problems:
                    raise ConfigError(problems)
        except ConfigError as err:
            first = err.problems[0]
            where = f"the cell {', '.join(overrides)}: "
            if first.file == SET:
                raise ConfigError([doc.problem(f"axes.{keys[first.line - 1]}", where + (
                    f"{first.path}: " if first.path else "") + first.message, key=True)]) from None
            raise ConfigError([doc.problem("axes", where + str(first), key=True)]) from None


__all__ = ["Cell", "Problem", "Range", "SweepSpec", "cell_seed", "cells", "load_sweep"]
