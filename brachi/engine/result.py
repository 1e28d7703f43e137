"""What one trial did: `TrialResult`, its record fields and its histories."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from brachi.measure.tracking import Track

__all__ = ["TrialResult"]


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
        """JSON-ready fields of result.json's `trials` entries."""
        return {
            "coefficients": self.coefficients,
            "performance": self.performance,
            "error": self.errors,
            "within_tolerance": self.within_tolerance,
            "cost": self.cost,
            "caught": self.caught,
            "held": self.held,
            "catch_time": self.catch_time,
            "release_time": self.release_time,
            "bar_to_bar": self.bar_to_bar,
            "closest_approach": self.closest_approach,
            "approach_speed": self.approach_speed,
            "approach_misalignment": self.approach_misalignment,
            "catch_work": self.catch_work,
            "catch_peak_force": self.catch_peak_force,
            "peak_joint_speed": self.peak_joint_speed,
            "peak_torque": self.peak_torque,
            "failure": self.failure,
        }

    @classmethod
    def from_summary(cls, summary: dict) -> TrialResult:
        """A trial as `summary()` recorded it (no histories, events or warnings): what a
        resumed run feeds its learner for a trial that already ran."""
        return cls(**{k: summary[k] for k in (
            "coefficients", "caught", "held", "catch_time", "release_time", "bar_to_bar",
            "performance", "within_tolerance", "peak_torque", "failure", "cost",
            "closest_approach", "approach_speed", "approach_misalignment", "catch_work",
            "catch_peak_force",
            "peak_joint_speed")},
            errors=summary["error"])
