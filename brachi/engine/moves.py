"""What continuous locomotion records: each move, a run's result, and where a move starts."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from brachi.sim.grip import GripState

__all__ = ["LocomotionResult", "Move", "MoveStart"]


@dataclass
class Move:
    """One bar-to-bar move. Times in s from the start of the run."""

    index: int
    free_hand: str
    from_bar: int
    to_bar: int
    release_time: float
    locomotion_time: float
    catch_time: float | None = None
    caught: bool = False
    performance: dict[str, float] = field(default_factory=dict)
    closest_approach: float | None = None  # m, the free grip site to the bar's axis (yz)
    approach_speed: float | None = None  # m/s, the grip site's speed there
    catch_work: float | None = None  # J, the catching grip's constraint work (CatchMeter)
    catch_peak_force: float | None = None  # N, the largest raw wrist force in that window

    @property
    def bar_to_bar(self) -> float | None:
        """s from the start of this move's locomotion to the sensed catch."""
        return None if self.catch_time is None else self.catch_time - self.locomotion_time

    def summary(self) -> dict:
        return {"from_bar": self.from_bar, "to_bar": self.to_bar,
                "free_hand": {"l": "left", "r": "right"}[self.free_hand],
                "release_time": self.release_time, "locomotion_time": self.locomotion_time,
                "catch_time": self.catch_time, "bar_to_bar": self.bar_to_bar,
                "caught": self.caught, "closest_approach": self.closest_approach,
                "approach_speed": self.approach_speed, "catch_work": self.catch_work,
                "catch_peak_force": self.catch_peak_force, "performance": self.performance}


@dataclass
class LocomotionResult:
    """What a run of moves did. failure: why the simulation stopped when it diverged (then
    also the stop reason); warnings: MuJoCo's, in the order it gave them."""

    moves: list[Move]
    fell: bool
    stop_reason: str
    duration: float
    frames: np.ndarray | None = None  # (F, nq) qpos at the frame times
    frame_times: np.ndarray | None = None
    failure: str | None = None
    warnings: list[str] = field(default_factory=list)
    starts: list[MoveStart] = field(default_factory=list)  # after each caught move

    @property
    def moves_completed(self) -> int:
        return sum(1 for m in self.moves if m.caught)

    def summary(self) -> dict:
        """JSON-ready fields of replay.json; failure and warnings only when there are any."""
        doc = {"moves": [m.summary() for m in self.moves],
               "moves_completed": self.moves_completed, "fell": self.fell,
               "stop_reason": self.stop_reason, "duration": self.duration}
        if self.failure is not None:
            doc["failure"] = self.failure
        if self.warnings:
            doc["warnings"] = list(self.warnings)
        return doc


@dataclass
class MoveStart:
    """Where a move starts: the rear hand has just let go of the bar behind. The simulator's
    whole integration state, the grips' anchors and state, and the set-points frozen at the
    catch (the next move blends from them). Running a move from it gives, bit for bit, what
    the run it was taken from did next."""

    index: int  # the move that starts here
    free_hand: str  # 'l'/'r': the hand that moves next
    from_bar: int
    step: int  # physics steps since the run began at rest
    time: float  # s since the run began
    held: np.ndarray  # the set-points frozen at the catch
    hand_offset: float  # m along x, support hand to free hand, at the first move's hang
    lanes: dict[str, float]  # m: each hand's x on the bars (see ContinuousRunner)
    state: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    eq_data: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    site_xpos: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    subtree_com: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    grips: GripState = field(repr=False, default_factory=GripState)

