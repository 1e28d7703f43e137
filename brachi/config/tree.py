"""The behaviour file's models: knots, behaviours, coordinators, the tree; and what Eq. 2
accepts of a timing coefficient (`timing_range`). Times in s, angles in rad."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import ConfigDict, Field, model_validator

from brachi.config.types import Finite, Name, Strict

__all__ = ["ONSET_MARGIN", "Behaviour", "BehaviourTree", "Coordinator", "Knot", "timing_names",
           "timing_range"]

ONSET_MARGIN = 0.02
"""Fraction of the window kept clear at each end by the (moved) onset in Eq. 2."""


class Knot(Strict):
    """One cubic-spline knot: a time (s from the coordinator's start) and an angle (rad) per
    channel of the behaviour's joint group."""

    model_config = ConfigDict(extra="allow", frozen=True, defer_build=True)

    t: Finite = Field(description="knot time, s from the coordinator's start")

    @property
    def angles(self) -> dict[str, float]:
        """Channel name -> angle (rad)."""
        return {k: float(v) for k, v in (self.model_extra or {}).items()}

    @model_validator(mode="after")
    def _finite_angles(self) -> Knot:
        for key, value in (self.model_extra or {}).items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                shown = str(value).lower() if isinstance(value, bool) else repr(value)
                raise ValueError(f"{key}: angle must be a number (rad), got {shown}")
            if not math.isfinite(value):
                raise ValueError(f"{key}: angle must be finite, got {value!r}")
        return self


class Behaviour(Strict):
    """A local behaviour: a feed-forward primitive for one joint group."""

    group: Name = Field(description="joint group driven by this behaviour")
    knots: list[Knot] = Field(min_length=2, description="cubic-spline knots, times increasing")
    amplitude: list[Name] = Field(
        default_factory=list,
        description="coefficient names whose product r_k scales the motion (Eqs. 1 and 4)",
    )
    timing: Name | None = Field(
        default=None, description="coefficient name t_k that moves the motion in time (Eq. 2)"
    )
    onset: Finite | None = Field(
        default=None,
        gt=0,
        description="s from the coordinator's start: the primitive moment that t_k moves (Eq. 2);"
        " default: the middle of the first and last knot times",
    )

    @model_validator(mode="after")
    def _knots_increase(self) -> Behaviour:
        times = [k.t for k in self.knots]
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise ValueError(
                    f"knots[{i}].t: knot times must increase ({times[i - 1]} then {times[i]})"
                )
        channels = set(self.knots[0].angles)
        for i, knot in enumerate(self.knots):
            if set(knot.angles) != channels:
                raise ValueError(
                    f"knots[{i}]: every knot must give the same channels "
                    f"({sorted(channels)}), got {sorted(knot.angles)}"
                )
        return self

    @property
    def onset_time(self) -> float:
        """s from the coordinator start that the timing coefficient moves."""
        if self.onset is not None:
            return self.onset
        return 0.5 * (self.knots[0].t + self.knots[-1].t)


class Coordinator(Strict):
    """A behaviour coordinator: a window of time and the local behaviours it runs."""

    start: Finite = Field(ge=0, description="t_st^m, s from the trial's start")
    release: Literal["none", "free hand"] = Field(
        default="none", description="which grip opens at the coordinator's start"
    )
    behaviours: dict[Name, Behaviour] = Field(
        min_length=1, description="local behaviour name -> behaviour, all run in this window"
    )


class BehaviourTree(Strict):
    """A behaviour file: joint groups, coordinators in time order, and the resting posture."""

    schema_: str | None = Field(
        default=None, alias="$schema", description="URL or path of this file's JSON Schema "
        "(for editors; brachi ignores it)"
    )
    name: Name = Field(description="name of the behaviour tree (text, no unit)")
    description: str = Field(default="", description="free text for people (no unit)")
    posture: dict[Name, Finite] = Field(
        default_factory=dict, description="joint -> rad held where no behaviour drives it"
    )
    joint_groups: dict[Name, dict[Name, list[Name]]] = Field(
        description="group -> channel -> joints driven together by one spline"
    )
    coordinators: dict[Name, Coordinator] = Field(
        min_length=1, description="coordinator name -> coordinator, in increasing start time"
    )
    end: Finite = Field(gt=0, le=60, description="s: the end of the last coordinator's window"
                        " (a trial simulates at most a minute)")

    @model_validator(mode="after")
    def _consistent(self) -> BehaviourTree:
        names = list(self.coordinators)
        starts = [c.start for c in self.coordinators.values()]
        for i in range(1, len(starts)):
            if starts[i] <= starts[i - 1]:
                raise ValueError(
                    f"coordinators.{names[i]}.start: coordinators must start in increasing "
                    f"time order ({starts[i - 1]} then {starts[i]})"
                )
        if self.end <= starts[-1]:
            raise ValueError(f"end: must come after the last coordinator's start ({starts[-1]})")
        for cname, coord in self.coordinators.items():
            for bname, beh in coord.behaviours.items():
                where = f"coordinators.{cname}.behaviours.{bname}"
                if beh.group not in self.joint_groups:
                    raise ValueError(f"{where}.group: no joint group named {beh.group!r}")
                channels = set(self.joint_groups[beh.group])
                given = set(beh.knots[0].angles)
                if given != channels:
                    raise ValueError(
                        f"{where}.knots: channels {sorted(given)} do not match group "
                        f"{beh.group!r} channels {sorted(channels)}"
                    )
        return self

    def windows(self) -> dict[str, tuple[float, float]]:
        """Coordinator name -> (t_st^m, t_st^(m+1)) in seconds."""
        names = list(self.coordinators)
        starts = [self.coordinators[n].start for n in names] + [self.end]
        return {n: (starts[i], starts[i + 1]) for i, n in enumerate(names)}

    def coefficient_names(self) -> list[str]:
        """Every coefficient named by a behaviour, in file order."""
        seen: dict[str, None] = {}
        for coord in self.coordinators.values():
            for beh in coord.behaviours.values():
                for name in [*beh.amplitude, *([beh.timing] if beh.timing else [])]:
                    seen.setdefault(name, None)
        return list(seen)



def timing_names(tree: BehaviourTree) -> set[str]:
    """The coefficients that move a motion in time (Eq. 2): each must stay above 0."""
    return {b.timing for c in tree.coordinators.values() for b in c.behaviours.values()
            if b.timing}


def timing_range(tree: BehaviourTree, name: str) -> tuple[float, float]:
    """The timing coefficient `name`'s values that Eq. 2 (`brachi.control.moved_onset`) takes
    as they are: beyond them the moved onset is clamped at the window's margin, so a larger
    (or smaller) value does nothing more. The intersection over the behaviours it times;
    (0, inf) if none."""
    low, high = 0.0, float("inf")
    windows = tree.windows()
    for cname, coord in tree.coordinators.items():
        t0, t1 = windows[cname]
        margin = ONSET_MARGIN * (t1 - t0)
        for behaviour in coord.behaviours.values():
            if behaviour.timing != name:
                continue
            tau = min(max(t0 + behaviour.onset_time, t0 + margin), t1 - margin)
            low = max(low, margin / (tau - t0))
            high = min(high, (t1 - margin - t0) / (tau - t0))
    return low, high
