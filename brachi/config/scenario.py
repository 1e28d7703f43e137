"""The scenario file's models: robot, grip, trial, tracker, indices, learning, continuous
locomotion. Units: seconds, metres, radians, kilograms, newtons."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from brachi.config.ladder import LadderSpec
from brachi.config.learners import LEARNERS
from brachi.config.targets import TargetsSpec
from brachi.config.types import Finite, Int, Name, Strict

__all__ = ["ContinuousSpec", "GripSpec", "IndexSpec", "Learner", "LearningSpec", "RobotSpec",
           "Scenario", "TargetsSpec", "TrackerSpec", "TrialSpec"]


class RobotSpec(Strict):
    mass_scale: Finite = Field(
        default=1.0, gt=0.2, lt=5.0, description="multiplies every body mass (dimensionless)"
    )
    free_hand: Literal["left", "right"] = Field(
        default="left", description="the hand that lets go and reaches for the target bar"
    )


class GripSpec(Strict):
    """When a gripper may close, slip and let go (see brachi.sim.grip)."""

    reach: Finite = Field(
        default=0.025, gt=0, le=0.025, description="m: the bar is in the jaw when its axis is "
        "this close to the grip site (the jaw's radius; a real hand's is no larger)"
    )
    max_speed: Finite = Field(
        default=0.5, gt=0, le=3.0, description="m/s: fastest hand speed, relative to the bar, "
        "at which the gripper can close (a jaw 0.025 m wide closing in about 50 ms keeps a bar "
        "moving at 0.5 m/s inside it)"
    )
    max_misalignment: Finite = Field(
        default=0.6, gt=0, le=1.6, description="rad: largest angle between hand and bar axes"
    )
    hold_force: Finite = Field(
        default=800.0, gt=0, description="N: the grip slips when its pin force exceeds this"
    )
    release_delay: Finite = Field(
        default=0.3, ge=0, le=5, description="s after a catch when the rear hand lets go"
    )


class TrialSpec(Strict):
    timestep: Finite = Field(default=0.002, gt=0.0002, le=0.005, description="s, physics step")
    hold: Finite = Field(default=1.0, gt=0, le=10,
                         description="s the robot must hang after the catch")


class TrackerSpec(Strict):
    rate: Finite = Field(default=60.0, gt=1, le=1000, description="Hz, marker sampling rate")
    noise: Finite = Field(default=0.0, ge=0, le=0.05, description="m, std of marker noise")
    filter: Finite | None = Field(
        default=None, gt=0,
        description="Hz, cut-off of the zero-phase low-pass (2nd-order Butterworth, run "
                    "forward and back) on each marker's samples; none: the raw samples",
    )
    markers: list[Name] = Field(
        default_factory=lambda: ["hand_l", "hand_r", "elbow_l", "elbow_r", "shoulder_l",
                                 "shoulder_r", "neck", "pelvis", "knee_l", "ankle_l"],
        description="robot marker sites the tracker follows",
    )

    @model_validator(mode="after")
    def _filter_below_nyquist(self) -> TrackerSpec:
        if self.filter is not None and self.filter >= self.rate / 2:
            raise ValueError(f"filter: {self.filter:g} Hz must be below half the rate "
                             f"({self.rate / 2:g} Hz)")
        return self


Quantity = Literal["marker", "cog", "com"]


class IndexSpec(Strict):
    """One performance index, written from a small vocabulary.

    kind:
      min_distance: min over the approach window of |P - Q| restricted to `axes`;
      angle: signed angle at the catch moment between the axis `of` (two markers) and
             `reference`, measured in the plane `axes`;
      deviation: signed (P - Q) along the single axis `axes` at the catch moment;
      speed: |dP/dt| (m/s) of the components `axes` at the catch moment;
      normal_angle: the angle (0 to pi/2) at the catch moment between the line `reference`
             and the normal of the plane through the three markers `of` (with of = [shoulder,
             elbow, hand]: the elbow's hinge, which a hand without a wrist turns with).
    P is a marker (`of: marker_name`), the tracker's centre of gravity (`of: cog`) or the
    true centre of mass (`of: com`); Q is `to`: target_bar (its axis) or target_point.
    """

    kind: Literal["min_distance", "angle", "deviation", "speed", "normal_angle"] = Field(
        description="min_distance (m), angle (rad), deviation (m), speed (m/s) or "
        "normal_angle (rad): see the class description"
    )
    of: Name | list[Name] = Field(description="marker name, 'cog', 'com', [marker, marker] "
                                  "(angle) or [marker, marker, marker] (normal_angle)")
    to: Literal["target_bar", "target_point"] = Field(
        default="target_point", description="Q: the target bar's axis, or the point on it at "
        "the x where the free hand started"
    )
    axes: Literal["x", "y", "z", "xy", "yz", "xz", "xyz"] = Field(
        default="xyz", description="world axes counted: the components of a distance, the plane "
        "of an angle, the one axis of a deviation"
    )
    reference: list[Finite] | None = Field(
        default=None, description="angle reference direction, a 3-vector in world axes (any "
        "length, dimensionless)"
    )
    target: Finite = Field(description="desired value p* (m or rad)")
    tolerance: Finite = Field(gt=0, description="|p - p*| counted as achieved (m or rad)")
    scale: Finite = Field(
        default=1.0, gt=0, description="divisor of the index in reports (m or rad, as the index)"
    )

    @model_validator(mode="after")
    def _shape(self) -> IndexSpec:
        if self.kind == "angle":
            if not (isinstance(self.of, list) and len(self.of) == 2):
                raise ValueError("of: an angle needs two markers [from, to]")
            if self.reference is None or len(self.reference) != 3:
                raise ValueError("reference: an angle needs a 3-vector")
            if len(self.axes) != 2:
                raise ValueError("axes: an angle is measured in a plane (e.g. yz)")
            if self.of[0] == self.of[1]:
                raise ValueError("of: an angle needs two different markers")
            if not any(self.reference["xyz".index(a)] for a in self.axes):
                raise ValueError(f"reference: has no component in the plane {self.axes}")
        elif self.kind == "normal_angle":
            if not (isinstance(self.of, list) and len(self.of) == 3):
                raise ValueError("of: a normal_angle needs three markers (a plane)")
            if len(set(self.of)) != 3:
                raise ValueError("of: a normal_angle needs three different markers")
            if self.reference is None or len(self.reference) != 3 or not any(self.reference):
                raise ValueError("reference: a normal_angle needs a non-zero 3-vector")
            if self.axes != "xyz":
                raise ValueError("axes: a normal_angle is measured in space (xyz)")
        elif isinstance(self.of, list):
            raise ValueError(f"of: {self.kind} takes one marker, 'cog' or 'com'")
        if self.kind == "deviation" and len(self.axes) != 1:
            raise ValueError("axes: a deviation is along one axis (x, y or z)")
        return self


Learner = Literal[tuple(LEARNERS)]  # the registry's names (brachi.config.learners)


class LearningSpec(Strict):
    learner: Learner = Field(
        default="newton", description="the learning rule: newton is the paper's"
    )
    coefficients: list[Name] = Field(min_length=1, description="coefficients learned, in order")
    alpha: Finite = Field(
        default=0.05, gt=0, le=0.5, description="added to one coefficient in each probe trial "
        "(dimensionless, like the coefficients)"
    )
    alphas: dict[Learner, Annotated[Finite, Field(gt=0, le=0.5)]] = Field(
        default_factory=dict, description="the probe offset of particular learners, by name, "
        "instead of alpha (a learner that keeps the W it measured may probe wider, above the "
        "tracker's noise)"
    )
    max_steps: Int = Field(default=5, ge=1, le=100, description="number of learning steps at most")
    max_change: Finite = Field(
        default=0.5, gt=0, description="largest |dr| per coefficient per step (safety clamp; "
        "dimensionless)"
    )
    bounds: tuple[Finite, Finite] = Field(
        default=(0.25, 2.5), description="every learned coefficient is kept inside [low, high] "
        "(dimensionless)"
    )
    success: Literal["catch", "catch_and_tolerance"] = Field(
        default="catch", description="what ends learning: a held catch, or also every index "
        "within tolerance"
    )

    @model_validator(mode="after")
    def _bounds_order(self) -> LearningSpec:
        low, high = self.bounds
        if not low < high:
            raise ValueError(f"bounds: low must be below high, got [{low:g}, {high:g}]")
        return self


class ContinuousSpec(Strict):
    """Continuous locomotion along the ladder (`brachi replay`)."""

    gait: Literal["hang", "swing"] = Field(
        default="hang",
        description="how one move follows another. hang: after a sensed catch the robot "
        "hangs from both bars for release_delay, the rear hand lets go and the next move "
        "starts there (its secondary swing, then locomotion: the paper's Figure 21). swing: "
        "the next move starts at the sensed catch itself: its rear hand lets go release_delay "
        "(times its release_timing coefficient) later and its tree plays from "
        "secondary_from, so a later move runs catch to catch and learns its own release")
    release_timing: Name | None = Field(
        default=None,
        description="gait swing: the coefficient (one of `coefficients`, dimensionless, 1: "
        "release_delay as given) that scales a later move's release_delay, learned with its "
        "other coefficients; the tree's coefficient of that name must drive nothing the "
        "later moves play")
    secondary_from: Finite | None = Field(
        default=None, ge=0,
        description="s of tree time where the secondary swing starts: the latter part of the "
        "preliminary swing; default half-way to locomotion")
    blend: Finite = Field(default=0.3, gt=0, le=2.0,
                          description="s to blend from the held set-points into the next move")
    release_delay: Finite | None = Field(
        default=None, ge=0, le=5,
        description="s from a sensed catch to the rear hand letting go, in continuous "
        "locomotion: the robot hangs from both bars meanwhile and its swing settles (default: "
        "grip.release_delay)")
    moves: Int = Field(
        default=1, ge=1, le=63,
        description="number of moves `brachi learn` learns, one after another from bar "
        "`ladder.start`: move k from where move k - 1's learned catch left the robot (1: the "
        "first alone)")
    learner: Learner | None = Field(
        default=None, description="the learning rule of the moves after the first (default: "
        "learning.learner); jacobian keeps the Jacobian of one move for the next")
    coefficients: list[Name] = Field(
        default_factory=list,
        description="coefficients learned for the moves after the first (default: learning's)")
    max_steps: Int | None = Field(
        default=None, ge=1, le=100,
        description="number of learning steps at most per later move (default: "
        "learning.max_steps)")
    success: Literal["catch", "catch_and_tolerance"] = Field(
        default="catch", description="what ends a later move's learning: a held catch, or "
        "also every index within tolerance")
    max_change: Finite | None = Field(
        default=None, gt=0,
        description="largest |dr| per coefficient per step of a later move's learning "
        "(dimensionless; default: learning.max_change)")
    attempts: Int = Field(
        default=3, ge=1, le=4,
        description="number of starts a later move's learning may take: from the move "
        "before's coefficients, then (when that ends without a held catch) from other "
        "learned moves', each with a fresh W")
    skills: Literal["none", "own"] = Field(
        default="none",
        description="own: each later move starts from the prediction of the skills the moves "
        "learned before it in this run give (`brachi.learning.skills`), with their W; none: "
        "as the learner starts it. `brachi learn --skills RUN_DIR` adds other runs' skills "
        "(and so implies own)")
    backtrack: Int = Field(
        default=0, ge=0, le=8,
        description="a later move not learned from where the move before's catch left the "
        "robot is tried again from up to this many other held catches of the move before, "
        "learned again under catch_and_tolerance from where it started (within every "
        "tolerance first, then by cost; under catch_and_tolerance only those), from its "
        "catch and, when that gives no other, from its other trials; the first one the move "
        "is learned from replaces the move before's catch (a safety rail; 0: none)")
    initial: dict[Name, Finite] = Field(
        default_factory=dict,
        description="coefficient values (dimensionless) the later moves start from, over move "
        "0's learned coefficients (default: none, move 0's): a periodic move's designed "
        "start, when it is not move 0's motion; a coefficient not in `coefficients` keeps "
        "its value in every later move")
    indices: dict[Name, IndexSpec | Literal["same"]] = Field(
        default_factory=dict,
        description="the indices the moves after the first are learned to, each a new index "
        "or `same` (the one of that name in `indices`); default: `indices`. A move that starts "
        "swinging reaches the bar in another posture than the first move's target motion, and "
        "its jaw closes only if the hand arrives slow")
    targets: TargetsSpec | None = Field(
        default=None, description="the later moves' targets over each move's gap and rise "
        "(tables of the later-move indices' change from their `target`); none: the same "
        "targets at every geometry")

    @model_validator(mode="after")
    def _release_timing_learned(self) -> ContinuousSpec:
        if self.release_timing is not None:
            if self.gait != "swing":
                raise ValueError("release_timing: a later move learns its release only in "
                                 "the swing gait (gait: swing), where it starts at the catch")
            if self.release_timing not in self.coefficients:
                raise ValueError(f"release_timing: '{self.release_timing}' is not one of "
                                 f"continuous.coefficients {list(self.coefficients)}")
        return self


class Scenario(Strict):
    """A scenario file: the behaviour file, robot, ladder and what to learn."""

    schema_: str | None = Field(
        default=None, alias="$schema", description="URL or path of this file's JSON Schema "
        "(for editors; brachi ignores it)"
    )
    name: Name = Field(description="name of the scenario, used for run folders (text, no unit)")
    description: str = Field(default="", description="free text for people (no unit)")
    behaviour: str = Field(description="path of the behaviour file, relative to this file")
    seed: Int = Field(default=0, ge=0, description="drives all randomness, e.g. tracker noise "
                      "(a whole number, no unit)")
    coefficients: dict[Name, Finite] = Field(
        default_factory=dict, description="initial values (dimensionless); every other "
        "coefficient starts at 1"
    )
    robot: RobotSpec = Field(default_factory=RobotSpec,
                             description="the robot: mass scale and which hand lets go")
    ladder: LadderSpec = Field(default_factory=LadderSpec,
                               description="the horizontal ladder: bars along x, in m")
    grip: GripSpec = Field(default_factory=GripSpec,
                           description="when a gripper may close, slip and let go (m, m/s, rad, "
                           "N, s)")
    trial: TrialSpec = Field(default_factory=TrialSpec,
                             description="one trial's physics step and hold time (s)")
    tracker: TrackerSpec = Field(default_factory=TrackerSpec,
                                 description="the marker tracker: rate (Hz), noise (m), markers")
    indices: dict[Name, IndexSpec] = Field(
        min_length=1, description="index name -> performance index (m or rad), in the order "
        "of the performance vector p"
    )
    learning: LearningSpec = Field(description="what is learned and how")
    targets: TargetsSpec | None = Field(
        default=None, description="the first move's targets over its gap and rise (tables of "
        "each index's change from its `target`, docs/design.md); none: the same targets at "
        "every geometry")
    continuous: ContinuousSpec = Field(default_factory=ContinuousSpec,
                                       description="continuous locomotion (`brachi replay`)")


