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
    approach_misalignment: float | None = None  # rad, its grip axis from the bar's there
    catch_work: float | None = None  # J, the catching grip's constraint work (CatchMeter)
    catch_peak_force: float | None = None  # N, the largest raw wrist force in that window
    catch_step: int | None = None  # the physics step of the sensed catch (its state's)
    # metered from the move before's sensed catch (move 0: from rest) to this one's, or to
    # the run's end without a catch (`ContinuousRunner.meter`)
    since: float | None = None  # s: the move before's sensed catch (None: from rest)
    distance: float = 0.0  # m along the ladder (y), from_bar to to_bar
    positive_work: float | None = None  # J: the servos' positive mechanical work
    peak_joint_speed: dict[str, float] = field(default_factory=dict)  # rad/s, by joint
    mass: float = 0.0  # kg, the robot's

    @property
    def bar_to_bar(self) -> float | None:
        """s from the start of this move's locomotion to the sensed catch."""
        return None if self.catch_time is None else self.catch_time - self.locomotion_time

    @property
    def catch_to_catch(self) -> float | None:
        """s from the move before's sensed catch to this one's (None for move 0 from rest)."""
        if self.catch_time is None or self.since is None:
            return None
        return self.catch_time - self.since

    @property
    def speed(self) -> float | None:
        """m/s along the ladder over the catch-to-catch time."""
        time = self.catch_to_catch
        return None if time is None else self.distance / time

    @property
    def cost_of_transport(self) -> float | None:
        """J/(kg m): the positive work per kg of robot per m along the ladder, up to a catch."""
        if not self.caught or self.positive_work is None or self.distance <= 0:
            return None
        return self.positive_work / (self.mass * self.distance)

    def summary(self) -> dict:
        return {"from_bar": self.from_bar, "to_bar": self.to_bar,
                "free_hand": {"l": "left", "r": "right"}[self.free_hand],
                "release_time": self.release_time, "locomotion_time": self.locomotion_time,
                "catch_time": self.catch_time, "bar_to_bar": self.bar_to_bar,
                "caught": self.caught, "closest_approach": self.closest_approach,
                "approach_speed": self.approach_speed,
                "approach_misalignment": self.approach_misalignment,
                "catch_work": self.catch_work,
                "catch_peak_force": self.catch_peak_force, "performance": self.performance,
                "catch_to_catch": self.catch_to_catch, "speed": self.speed,
                "positive_work": self.positive_work,
                "cost_of_transport": self.cost_of_transport,
                "peak_joint_speed": self.peak_joint_speed}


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
    speed_limits: dict[str, float] = field(default_factory=dict)  # rad/s: no-load, by joint

    @property
    def moves_completed(self) -> int:
        return sum(1 for m in self.moves if m.caught)

    def summary(self) -> dict:
        """JSON-ready fields of replay.json; failure and warnings only when there are any."""
        doc = {"moves": [m.summary() for m in self.moves],
               "moves_completed": self.moves_completed, "fell": self.fell,
               "stop_reason": self.stop_reason, "duration": self.duration,
               "pace": self.pace()}
        if self.failure is not None:
            doc["failure"] = self.failure
        if self.warnings:
            doc["warnings"] = list(self.warnings)
        return doc


    def pace(self) -> dict:
        """Pace and energy of the consecutive catches from the start: `total` from rest (move
        0's preliminary swing included) to the last catch, `periodic` over the later moves
        (from move 0's catch on): moves, time (s), distance (m), speed (m/s), positive work
        (J) and cost of transport (J/(kg m)); catch_to_catch: the later moves' median, min
        and max (s); the largest joint speed over them against the servos' no-load speeds."""
        done = [m for m in self.moves if m.caught]  # a run stops at its first miss

        def stretch(moves: list[Move], begin: float) -> dict:
            distance = sum(m.distance for m in moves)
            time = moves[-1].catch_time - begin
            work = sum(m.positive_work for m in moves)
            mass = moves[-1].mass
            return {"moves": len(moves), "time": time, "distance": distance,
                    "speed": distance / time, "positive_work": work,
                    "cost_of_transport": work / (mass * distance) if distance > 0 else None}

        doc: dict = {"total": None, "periodic": None, "catch_to_catch": None}
        if done and all(m.positive_work is not None for m in done):
            first = done[0]
            doc["total"] = stretch(done, 0.0 if first.since is None else first.since)
            later = done[1:] if first.since is None else done
            if later:
                doc["periodic"] = stretch(later, later[0].since)
                times = sorted(m.catch_to_catch for m in later)
                doc["catch_to_catch"] = {"median": float(np.median(times)),
                                         "min": times[0], "max": times[-1]}
        peaks = [m.peak_joint_speed for m in done if m.peak_joint_speed]
        if peaks and self.speed_limits:
            joints = list(self.speed_limits)
            peak = {j: max(p[j] for p in peaks) for j in joints}
            ratio = {j: peak[j] / self.speed_limits[j] for j in joints}
            worst = max(joints, key=ratio.get)
            doc["peak_joint_speed"] = peak
            doc["speed_limits"] = dict(self.speed_limits)
            doc["peak_speed_ratio"] = {"joint": worst, "ratio": ratio[worst]}
        return doc


@dataclass
class MoveStart:
    """Where a move starts: the rear hand has just let go of the bar behind (gait hang), or
    the catch before was just sensed, both hands holding (gait swing). The simulator's whole
    integration state, the grips' anchors and state, the set-points frozen at the catch (the
    next move blends from them), and what the servos did since that catch (`since`, `work`,
    `peak`: the next move's catch-to-catch metering goes on from them). Running a move from it
    gives, bit for bit, what the run it was taken from did next."""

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
    # what the move just caught metered since the move before's catch, up to here
    since: float | None = None  # s: the catch the next catch-to-catch time counts from
    work: float = 0.0  # J: the servos' positive work since that catch
    peak: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))  # rad/s

