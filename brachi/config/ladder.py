"""The ladder's models: bars given one by one, or a uniform ladder. Lengths in m."""

from __future__ import annotations

from pydantic import Field, model_serializer, model_validator

from brachi.config.types import Finite, Int, Strict

__all__ = ["GAP_RANGE", "UNIFORM", "BarSpec", "LadderSpec"]


class BarSpec(Strict):
    """One bar of a ladder given bar by bar: its axis, parallel to x."""

    y: Finite = Field(ge=-50.0, le=50.0, description="m along the ladder (the travel direction)")
    z: Finite = Field(gt=1.2, le=10.0, description="m, the bar's axis above the floor (the "
                      "robot, about 1 m tall, hangs clear of it)")


UNIFORM = ("spacing", "height", "count")
GAP_RANGE = (0.2, 1.0)  # m between neighbouring bar axes along y: what the ~1 m robot can span


class LadderSpec(Strict):
    """The ladder: uniform (`spacing`, `height`, `count`) or bar by bar (`bars`). The uniform
    form means the same as its expansion, bar i at y = i * spacing, z = height."""

    spacing: Finite = Field(default=0.40, ge=GAP_RANGE[0], le=GAP_RANGE[1],
                            description="m between bar axes along y")
    height: Finite = Field(default=2.0, gt=1.2, le=10.0, description="m, bar axes above the floor")
    count: Int = Field(default=3, ge=2, le=64, description="number of bars")
    bars: list[BarSpec] | None = Field(
        default=None, min_length=2, max_length=64,
        description="the bar axes in travel order (y increasing, gaps 0.2-1.0 m), instead of "
        "spacing, height and count")
    radius: Finite = Field(default=0.015, gt=0.005, le=0.02, description="m, bar radius")
    length: Finite = Field(default=1.2, gt=0.2, le=5.0, description="m, bar length along x")
    start: Int = Field(default=0, ge=0, description="index of the bar the robot hangs from")
    target: Int = Field(default=1, ge=0, description="index of the bar to catch")

    @model_validator(mode="before")
    @classmethod
    def _one_form(cls, data: object) -> object:
        if isinstance(data, dict) and data.get("bars") is not None:
            given = [k for k in UNIFORM if k in data]
            if given:
                raise ValueError(f"{given[0]}: a ladder is uniform (spacing, height, count) or "
                                 "a list of bars, not both")
            if isinstance(data["bars"], list):
                data = {**data, "count": len(data["bars"])}
        return data

    @model_validator(mode="after")
    def _bars_exist(self) -> LadderSpec:
        bars = self.bars or []
        for i, (b, a) in enumerate(zip(bars, bars[1:], strict=False), start=1):
            gap = a.y - b.y
            if gap <= 0:
                raise ValueError(f"bars[{i}].y: y must increase along the ladder (travel order), "
                                 f"got {a.y:g} after {b.y:g}")
            if not GAP_RANGE[0] <= gap <= GAP_RANGE[1]:
                raise ValueError(f"bars[{i}].y: the gap from bar {i - 1} is {gap:.3g} m, outside "
                                 f"{GAP_RANGE[0]:g}-{GAP_RANGE[1]:g} m")
        for key in ("start", "target"):
            if getattr(self, key) >= self.count:
                raise ValueError(
                    f"{key}: bar {getattr(self, key)} does not exist (count {self.count})"
                )
        if self.start == self.target:
            raise ValueError("target: must differ from start")
        if self.target < self.start:
            raise ValueError(f"target: bar {self.target} comes before the start bar "
                             f"{self.start}: the robot moves along the ladder in travel order "
                             "(y increasing), so the target is a bar after the start")
        return self

    @model_serializer(mode="wrap")
    def _dump(self, handler):  # one form only, so a dump validates again
        data = handler(self)
        for key in UNIFORM if self.bars is not None else ("bars",):
            data.pop(key, None)
        return data

    @property
    def axes(self) -> list[tuple[float, float]]:
        """(y, z) of each bar's axis, m, in travel order."""
        if self.bars is not None:
            return [(b.y, b.z) for b in self.bars]
        return [(i * self.spacing, self.height) for i in range(self.count)]

    def gap(self, bar: int) -> float:
        """m along y from bar `bar - 1` to bar `bar` (to the nm: 0.4, not 0.4000000000000001)."""
        return round(self.axes[bar][0] - self.axes[bar - 1][0], 9)

    def rise(self, bar: int) -> float:
        """m up from bar `bar - 1` to bar `bar` (negative: a drop; to the nm)."""
        return round(self.axes[bar][1] - self.axes[bar - 1][1], 9)

    def expanded(self) -> LadderSpec:
        """The same ladder bar by bar."""
        data = {k: v for k, v in self.model_dump().items() if k not in UNIFORM}
        return LadderSpec.model_validate({
            **data, "bars": [{"y": y, "z": z} for y, z in self.axes]})

    def first(self, count: int) -> LadderSpec:
        """The ladder of its first `count` bars (a uniform ladder may also grow)."""
        if self.bars is None:
            return LadderSpec.model_validate({**self.model_dump(), "count": count})
        return LadderSpec.model_validate({**self.model_dump(), "bars": [
            b.model_dump() for b in self.bars[:count]]})
