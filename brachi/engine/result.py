"""What one trial did: `TrialResult`, its record fields and its histories."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from brachi.measure.tracking import Track
from brachi.runs.records import TRIAL_FIELDS

__all__ = ["TrialResult"]

ATTRIBUTE = {"error": "errors"}  # a record field whose TrialResult attribute is named apart


@dataclass
class TrialResult:
    """What one trial did. Times in s, torques in N m, indices in m or rad.

    closest_approach: the simulator's (not the tracker's) least distance, m, between the free
    hand's grip site and the target bar's axis before any catch; approach_speed: the grip
    site's speed there, m/s (at a catch, the speed the jaw closed at);
    approach_misalignment: the angle there between the grip axis and the bar, rad; catch_work:
    the work (J) of the catching grip's constraint forces on the robot over the catch window
    (None without a catch); catch_peak_force: the largest raw wrist force (N) in that window;
    peak_joint_speed: the largest |joint velocity| over the trial, by joint, rad/s; cost:
    sqrt of the mean over indices of (error / tolerance)^2.
    """

    coefficients: dict[str, float]
    caught: bool
    held: bool
    catch_time: float | None
    release_time: float | None
    bar_to_bar: float | None
    performance: dict[str, float]
    errors: dict[str, float]
    within_tolerance: dict[str, bool]
    peak_torque: dict[str, float]
    failure: str | None = None
    cost: float = float("nan")
    closest_approach: float | None = None
    approach_speed: float | None = None
    approach_misalignment: float | None = None
    catch_work: float | None = None
    catch_peak_force: float | None = None
    peak_joint_speed: dict[str, float] = field(default_factory=dict)
    events: list = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)  # MuJoCo's, in the order it gave them
    track: Track | None = None
    desired: np.ndarray | None = None
    actual: np.ndarray | None = None
    torque: np.ndarray | None = None

    @property
    def success(self) -> bool:
        return self.caught and self.held and self.failure is None

    def summary(self) -> dict:
        """JSON-ready fields of the trial's record (`brachi.runs.records.TrialFields`, in
        its order): what trials.jsonl and result.json's `trials` entries hold after the
        trial's place."""
        return {name: getattr(self, ATTRIBUTE.get(name, name)) for name in TRIAL_FIELDS}

    @classmethod
    def from_summary(cls, summary: dict) -> TrialResult:
        """A trial as `summary()` recorded it (no histories, events or warnings): what a
        resumed run feeds its learner for a trial that already ran."""
        return cls(**{ATTRIBUTE.get(name, name): summary[name] for name in TRIAL_FIELDS})
