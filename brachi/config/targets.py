"""The scenario file's `targets:` (and `continuous.targets:`): the targets p* over a move's
geometry, as tables of each index's change over nodes of gap and rise (m)."""

from __future__ import annotations

from pydantic import Field, model_validator

from brachi.config.types import Finite, Name, Strict

__all__ = ["TargetsSpec"]


def _increasing(values: list[float], what: str) -> None:
    for i in range(1, len(values)):
        if values[i] <= values[i - 1]:
            raise ValueError(f"{what}.{i}: the nodes must increase ({values[i - 1]:g} then "
                             f"{values[i]:g})")


class TargetsSpec(Strict):
    """The targets p* over a move's geometry: an index's target at gap g and rise h (m) is
    its `target` plus its `change` table read at (g, h). A table has a row per node of
    `gaps` and in each row a value per node of `rises`; between nodes it is read bilinearly,
    and outside them at the nearest geometry the nodes cover (the change held at the edge).
    An index with no table keeps its `target` at every geometry. brachi resolves the targets
    once per move (`brachi.measure.targets`); the learners and results see plain numbers."""

    gaps: list[Finite] = Field(min_length=1, max_length=64, description="m: the nodes' gaps "
                               "(bar to bar along y), increasing; a row of each table per gap")
    rises: list[Finite] = Field(min_length=1, max_length=64, description="m: the nodes' rises "
                                "(up from the bar the move starts at; negative: a drop), "
                                "increasing; a value in each row per rise")
    change: dict[Name, list[list[Finite]]] = Field(
        default_factory=dict, description="index name -> p* - target at each node (m or rad, "
        "as the index): a row per gap, a value per rise")

    @model_validator(mode="after")
    def _shape(self) -> TargetsSpec:
        _increasing(self.gaps, "gaps")
        _increasing(self.rises, "rises")
        for name, rows in self.change.items():
            if len(rows) != len(self.gaps):
                raise ValueError(f"change.{name}: {len(rows)} rows for {len(self.gaps)} gaps "
                                 "(a row per gap)")
            for i, row in enumerate(rows):
                if len(row) != len(self.rises):
                    raise ValueError(f"change.{name}.{i}: {len(row)} values for "
                                     f"{len(self.rises)} rises (a value per rise)")
        return self
