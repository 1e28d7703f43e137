"""Continuous locomotion: move after move along the ladder, arms swapping roles.

Move 0 is the behaviour tree as a single trial runs it. When the catching arm's wrist
force/torque sensor reads the body's load (not the simulator's contact state), the controller
freezes its set-points, lets the rear hand go `grip.release_delay` later, and starts the next
move: the latter half of the preliminary swing serves as the secondary swing (the tree from
`continuous.secondary_from` on), then locomotion, with left and right joints swapped. Each
move blends from the frozen set-points into the tree's over `continuous.blend` seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from brachi.config.models import BehaviourTree, IndexSpec, Scenario
from brachi.control import desired_trajectories
from brachi.measure.tracking import Record, sample
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR
from brachi.sim.stepper import LoadSense, Stepper
from brachi.sim.task import PREFIX
from brachi.trial import TrialRunner, approach_performance

OTHER = {"l": "r", "r": "l"}


def mirrored(name: str) -> str:
    """The left/right twin of a joint or marker name (unchanged when it has no side)."""
    for a, b in (("_l", "_r"), ("_r", "_l")):
        if name.endswith(a):
            return name[: -len(a)] + b
    return name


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

    @property
    def bar_to_bar(self) -> float | None:
        """s from the start of this move's locomotion to the sensed catch."""
        return None if self.catch_time is None else self.catch_time - self.locomotion_time

    def summary(self) -> dict:
        return {"from_bar": self.from_bar, "to_bar": self.to_bar,
                "free_hand": {"l": "left", "r": "right"}[self.free_hand],
                "release_time": self.release_time, "locomotion_time": self.locomotion_time,
                "catch_time": self.catch_time, "bar_to_bar": self.bar_to_bar,
                "caught": self.caught, "performance": self.performance}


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


class ContinuousRunner(TrialRunner):
    """Runs several moves in a row on one compiled model (the ladder must be long enough)."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree) -> None:
        super().__init__(scenario, tree)
        self.mirror = np.array([self.joints.index(mirrored(j)) for j in self.joints])
        spec = scenario.continuous
        self.secondary_from = (spec.secondary_from if spec.secondary_from is not None
                               else 0.5 * self.locomotion_start)
        self.blend = spec.blend
        self._all_sites = {n: self.model.site(f"{PREFIX}{n}").id for n in
                           sorted({*self.markers, *(mirrored(m) for m in self.markers)})}
        other = {"left": "right", "right": "left"}[scenario.robot.free_hand]
        self.cog_mirror = cog_model(self.model, other, prefix=PREFIX)

    def _move_desired(self, coeffs: dict[str, float], tau0: float, side: str) -> np.ndarray:
        """Set-points (steps x actuators) from tree time tau0 to the end, for free hand side."""
        n = int(math.ceil((self.tree.end + 0.2 - tau0) / self.dt)) + 1
        tau = tau0 + np.arange(n) * self.dt
        desired = desired_trajectories(self.tree, self.joints, coeffs, tau)
        return desired if side == self.free else desired[:, self.mirror]

    def run_moves(self, moves: int, first: dict[str, float] | None = None,
                  periodic: dict[str, float] | None = None, frame_rate: float = 0.0,
                  seed: int = 0) -> LocomotionResult:
        """Run up to `moves` moves; stop at a miss, a fall or a divergence (a MuJoCo warning,
        a non-finite or absurd velocity). frame_rate > 0 keeps qpos.

        first: coefficients of move 1; periodic: of the later moves (default: first's).
        """
        ladder = self.scenario.ladder
        moves = min(moves, ladder.count - 1 - ladder.start)
        desired = self._move_desired(self.coefficients(first), 0.0, self.free)
        with Stepper(self.model, self.data, self.grips) as stepper:
            stepper.hang(self.scenario, dict(zip(self.joints, desired[0], strict=True)),
                         armed={})
            schedule = _MoveSchedule(self, stepper, moves, desired,
                                     self.coefficients(first, periodic), frame_rate)
            last = stepper.run(schedule.limit, schedule)
        self.last_events = list(stepper.state.events)
        self._measure_moves(schedule.log, schedule.sites[:last + 1], schedule.com[:last + 1],
                            list(self._all_sites), seed)
        frames, every = schedule.frames, schedule.frame_every
        return LocomotionResult(
            moves=schedule.log, fell=schedule.fell,
            stop_reason=stepper.failure or schedule.reason or "time limit",
            duration=float(self.data.time),
            frames=np.array(frames) if frames else None,
            frame_times=np.arange(len(frames)) * every * self.dt if frames else None,
            failure=stepper.failure, warnings=list(stepper.warnings))

    def _measure_moves(self, log: list[Move], sites: np.ndarray, com: np.ndarray,
                       names: list[str], seed: int) -> None:
        """Each move's performance indices, with marker names mirrored for right-hand moves."""
        time = np.arange(len(sites)) * self.dt
        record = Record(time=time, sites=dict(zip(names, sites.transpose(1, 0, 2),
                                                  strict=True)), com=com)
        ladder = self.scenario.ladder
        rng = np.random.default_rng(seed)
        for move in log:
            mirror = move.free_hand != self.free
            specs = {n: mirror_spec(s) if mirror else s
                     for n, s in self.scenario.indices.items()}
            markers = [mirrored(m) if mirror else m for m in self.markers]
            cog = self.cog if not mirror else self.cog_mirror
            track = sample(record, markers, rate=self.scenario.tracker.rate,
                           noise=self.scenario.tracker.noise, rng=rng, cog_model=cog,
                           cutoff=self.scenario.tracker.filter)
            bar = (move.to_bar * ladder.spacing, ladder.height)
            # a trial's rule: the approach ends at the catch, or without one at the moment
            # the free hand came nearest the bar within the locomotion coordinators' span
            span = (move.locomotion_time,
                    min(move.locomotion_time + self.window[1] - self.window[0], float(time[-1])))
            if span[1] <= span[0]:
                continue
            hand = f"hand_{move.free_hand}"
            k0 = int(round(move.release_time / self.dt))
            free_x = float(sites[min(k0, len(sites) - 1), names.index(hand), 0])
            move.performance = approach_performance(specs, track, hand, span, bar,
                                                    move.catch_time, free_x)


class _MoveSchedule:
    """Continuous locomotion's side of the step loop: which set-points each step takes (the
    move's table, blended from the frozen ones; frozen from the sensed catch on), when each
    hand lets go, when a move starts, misses or the run ends."""

    def __init__(self, runner: ContinuousRunner, stepper: Stepper, moves: int,
                 desired: np.ndarray, periodic: dict[str, float], frame_rate: float) -> None:
        scenario, dt = runner.scenario, runner.dt
        self.runner, self.stepper, self.moves = runner, stepper, moves
        self.data, self.state, self.periodic = runner.data, stepper.state, periodic
        self.sense = LoadSense(runner.model, runner.grips)
        self.delay_steps = int(round(scenario.grip.release_delay / dt))
        self.hold_steps = int(round(scenario.trial.hold / dt))
        self.blend_steps = max(1, int(round(runner.blend / dt)))
        ladder = scenario.ladder
        self.move = Move(0, runner.free, ladder.start, ladder.start + 1,
                         release_time=runner.locomotion_start,
                         locomotion_time=runner.locomotion_start)
        self.log = [self.move]
        self.side, self.tau0, self.desired, self.start = runner.free, 0.0, desired, 0
        self.held: np.ndarray | None = None
        self.blend_from = desired[0].copy()
        self.rear_release: int | None = None
        self.fell, self.reason = False, ""
        self.ids = list(runner._all_sites.values())
        per_move = runner.tree.end - runner.secondary_from + scenario.grip.release_delay + 0.5
        self.limit = int(math.ceil((runner.tree.end + moves * per_move + 1.0) / dt))
        self.sites = np.empty((self.limit + 1, len(self.ids), 3))
        self.com = np.empty((self.limit + 1, 3))
        self.frame_every = int(round(1.0 / (frame_rate * dt))) if frame_rate > 0 else 0
        self.frames: list[np.ndarray] = []

    def record(self, i: int) -> None:
        data = self.data
        self.sites[i] = data.site_xpos[self.ids]
        self.com[i] = data.subtree_com[self.runner._torso]
        if self.frame_every and i % self.frame_every == 0:
            self.frames.append(data.qpos.copy())

    def controls(self, i: int) -> np.ndarray:
        runner, move, side = self.runner, self.move, self.side
        k = i - self.start  # steps into this move's set-point table
        locomotion = k >= int(round((runner.locomotion_start - self.tau0) / runner.dt))
        if move.index == 0 and locomotion and \
                self.state.holding[side] == runner.scenario.ladder.start:
            self.stepper.open(side)
        self.stepper.check.armed = {side: move.to_bar} if locomotion and self.held is None \
            else {}
        if self.held is not None:
            return self.held
        w = min(1.0, k / self.blend_steps) if move.index > 0 else 1.0
        w = w * w * (3 - 2 * w)  # smoothstep from the held set-points
        desired = self.desired
        return (1 - w) * self.blend_from + w * desired[min(k, len(desired) - 1)]

    def after_step(self, i: int, caught: str | None) -> None:
        runner, move, side, stepper = self.runner, self.move, self.side, self.stepper
        t = (i + 1) * runner.dt
        if self.held is None and self.state.holding[side] == move.to_bar and \
                self.sense(self.data, side):  # the catching arm's sensor: it carries the body
            move.catch_time, move.caught = t, True
            self.held = self.data.ctrl.copy()
            self.rear_release = i + 1 + self.delay_steps
        if stepper.none_held:
            self.fell, self.reason, stepper.stop = True, f"fell at t={t:.2f} s", i + 1
        elif self.held is None and \
                self.tau0 + (i - self.start) * runner.dt > runner.tree.end + 0.1:
            self.reason = f"move {move.index + 1} missed bar {move.to_bar}"
            stepper.stop = i + 1
        elif i + 1 == self.rear_release:
            self._next_move(i, t)

    def _next_move(self, i: int, t: float) -> None:
        """The rear hand lets go; the next move starts, or the run hangs on a hold and ends."""
        runner, move, stepper = self.runner, self.move, self.stepper
        self.rear_release = None
        other = OTHER[self.side]
        if self.state.holding[other] != NO_BAR:
            stepper.open(other)
        if len(self.log) == self.moves:  # hang on from the last bar to show it holds
            stepper.stop, self.reason = i + 1 + self.hold_steps, f"{self.moves} moves done"
            return
        self.side, self.tau0 = other, runner.secondary_from
        self.desired = runner._move_desired(self.periodic, self.tau0, other)
        self.start, self.blend_from, self.held = i + 1, self.held, None
        self.sense.reset()
        self.move = Move(len(self.log), other, move.to_bar, move.to_bar + 1, release_time=t,
                         locomotion_time=t + runner.locomotion_start - self.tau0)
        self.log.append(self.move)


def mirror_flips(spec: IndexSpec) -> bool:
    """Whether the left/right mirror image of a motion has this index's sign flipped."""
    return (spec.kind == "angle" and "x" in spec.axes) or (
        spec.kind == "deviation" and spec.axes == "x")


def mirror_spec(spec: IndexSpec) -> IndexSpec:
    """The index of the left/right mirror image: a mirror across x = 0 swaps the sides'
    markers, flips x components and the sense of angles in planes containing x."""
    of = [mirrored(o) for o in spec.of] if isinstance(spec.of, list) else mirrored(spec.of)
    update: dict = {"of": of}
    if spec.kind == "angle" and "x" in spec.axes:
        x, y, z = spec.reference
        update["reference"] = [-x, y, z]
    if mirror_flips(spec):
        update["target"] = -spec.target
    return spec.model_copy(update=update)


__all__ = ["ContinuousRunner", "Move", "LocomotionResult", "mirror_flips", "mirror_spec",
           "mirrored"]
