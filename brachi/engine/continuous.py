"""Continuous locomotion: move after move along the ladder, arms swapping roles.

Move 0 is the behaviour tree as a single trial runs it. When the catching arm's wrist
force/torque sensor reads the body's load (not the simulator's contact state), the controller
freezes its set-points, lets the rear hand go `continuous.release_delay` later, and starts the next
move: the latter half of the preliminary swing serves as the secondary swing (the tree from
`continuous.secondary_from` on), then locomotion, with left and right joints swapped. Each
move blends from the frozen set-points into the tree's over `continuous.blend` seconds. In the
swing gait (`continuous.gait: swing`) the next move starts at the sensed catch itself, holds
the frozen set-points for its release delay (times its `continuous.release_timing`
coefficient), then lets go with the rear hand and plays its tree (`MoveSchedule`). Each move's
servo work and joint speeds are metered from the move before's catch to its own (`meter`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.control import desired_trajectories
from brachi.engine.approach import approach_performance
from brachi.engine.mirror import OTHER, mirror_spec, mirrored
from brachi.engine.move_schedule import MoveSchedule
from brachi.engine.moves import LocomotionResult, Move, MoveStart
from brachi.engine.trial import TrialRunner
from brachi.measure.tracking import Record, sample
from brachi.sim.cog_model import cog_model
from brachi.sim.energy import positive_power, robot_mass, running_sum
from brachi.sim.grip import GripState
from brachi.sim.robot import SIDES
from brachi.sim.sensors import LINVEL, POS, XAXIS, columns, site_columns
from brachi.sim.stepper import Stepper
from brachi.sim.task import PREFIX, GripCheck

__all__ = ["ContinuousRunner", "LocomotionResult", "Move", "MoveColumns", "MoveStart",
           "check_release_timing"]


@dataclass(frozen=True)
class MoveColumns:
    """Where the C engine's sensor and state rows hold what a move reads: every marker of
    either side (site), each grip site's position, velocity and grip axis's x component and
    each wrist's force (by side), and qpos in a state row."""

    site: np.ndarray
    grip: dict[str, np.ndarray]
    speed: dict[str, np.ndarray]
    xaxis: dict[str, int]
    wrist: dict[str, np.ndarray]
    qpos: slice

    @classmethod
    def of(cls, model: mujoco.MjModel, sites: list[str], force_adr: dict[str, int]
           ) -> MoveColumns:
        qpos = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        return cls(site=site_columns(model, POS, sites),
                   grip={s: columns(model, f"{POS}grip_{s}") for s in SIDES},
                   speed={s: columns(model, f"{LINVEL}{s}") for s in SIDES},
                   xaxis={s: int(columns(model, f"{XAXIS}{s}")[0]) for s in SIDES},
                   wrist={s: np.arange(force_adr[s], force_adr[s] + 3) for s in SIDES},
                   qpos=slice(qpos, qpos + model.nq))


STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def check_release_timing(tree: BehaviourTree, secondary_from: float, name: str) -> None:
    """The swing gait's release coefficient must time the release alone: no behaviour
    of a coordinator the later moves play (from `secondary_from` on, s) may name it, but one
    whose primitive is flat (every knot the same: Eqs. 1 and 2 leave it as it is)."""
    windows = tree.windows()
    for cname, coord in tree.coordinators.items():
        if windows[cname][1] <= secondary_from:
            continue
        for bname, behaviour in coord.behaviours.items():
            flat = all(k.angles == behaviour.knots[0].angles for k in behaviour.knots)
            if not flat and (name == behaviour.timing or name in behaviour.amplitude):
                raise ValueError(
                    f"continuous.release_timing: '{name}' is also a coefficient of "
                    f"coordinators.{cname}.behaviours.{bname}, which the later moves play "
                    f"(the tree from secondary_from {secondary_from:g} s on): give "
                    "a coefficient that drives nothing there")
    if name not in tree.coefficient_names():
        raise ValueError(f"continuous.release_timing: no behaviour names coefficient "
                         f"'{name}'")


class ContinuousRunner(TrialRunner):
    """Runs several moves in a row on one compiled model (the ladder must be long enough)."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree, engine: str = "c") -> None:
        super().__init__(scenario, tree, engine=engine)
        self.mirror = np.array([self.joints.index(mirrored(j)) for j in self.joints])
        spec = scenario.continuous
        self.secondary_from = (spec.secondary_from if spec.secondary_from is not None
                               else 0.5 * self.locomotion_start)
        if spec.release_timing is not None:
            check_release_timing(self.tree, self.secondary_from, spec.release_timing)
        self.blend = spec.blend
        self.all_sites = {n: self.model.site(f"{PREFIX}{n}").id for n in
                           sorted({*self.markers, *(mirrored(m) for m in self.markers)})}
        other = {"left": "right", "right": "left"}[scenario.robot.free_hand]
        self.hand_offset = 0.0  # m along x from the support hand to the free one, at the hang
        # m: the x each hand holds the bars at: the support hand's at the hang, the free
        # hand's where move 0 caught. A later move aims the free hand at its lane, not at
        # where the other hand happens to be, so a small error per move does not add up.
        self.lanes: dict[str, float] = {}
        self.cog_mirror = cog_model(self.model, other, prefix=PREFIX)
        self._eq = np.array([i for side in sorted(self.grips.eq) for i in self.grips.eq[side]])
        self.move_cols = MoveColumns.of(self.model, list(self.all_sites), self.grips.force_adr)
        self.damping = self.model.dof_damping[self.dof].copy()  # N m s/rad, by servo
        self.mass = robot_mass(self.model, self.torso)
        self._scratch: mujoco.MjData | None = None  # `scratch`: made on first use
        # choose(move, free hand, from bar) -> coefficients: each later move's, chosen at its
        # start from what the robot measures then (a skills' prediction); None: the plan's
        self.choose: Callable[[int, str, int], dict[str, float]] | None = None

    def scratch(self) -> mujoco.MjData:
        """An MjData of this runner's model to measure a state in, apart from the one it
        steps (`brachi.engine.situation`)."""
        if self._scratch is None:
            self._scratch = mujoco.MjData(self.model)
        return self._scratch

    def move_desired(self, coeffs: dict[str, float], tau0: float, side: str) -> np.ndarray:
        """Set-points (steps x actuators) from tree time tau0 to the end, for free hand side."""
        n = int(math.ceil((self.tree.end + 0.2 - tau0) / self.dt)) + 1
        tau = tau0 + np.arange(n) * self.dt
        desired = desired_trajectories(self.tree, self.joints, coeffs, tau)
        return desired if side == self.free else desired[:, self.mirror]

    def plan_coefficients(self, plan: Sequence[dict[str, float] | None]) -> list[dict]:
        """Every coefficient of each move of `plan` (move k takes plan[k], the last entry for
        the moves after it; names a later entry leaves out come from the first)."""
        plan = list(plan) or [None]
        first = self.coefficients(plan[0])
        return [first, *(self.coefficients(first, values) for values in plan[1:])]

    def run_moves(self, moves: int, plan: Sequence[dict[str, float] | None] = (),
                  frame_rate: float = 0.0, seed: int = 0,
                  start: MoveStart | None = None) -> LocomotionResult:
        """Run up to `moves` moves; stop at a miss, a fall or a divergence (a MuJoCo warning,
        a non-finite or absurd velocity). frame_rate > 0 keeps qpos.

        plan: the coefficients of each move (see `plan_coefficients`; default all the
        scenario's). start: begin at that move's start (`MoveStart`, taken by an earlier
        run of the same scenario) instead of hanging at rest; plan[0] is then that move's.
        Every caught move's start, and the start of the move after the last, are in
        `LocomotionResult.starts`.
        """
        ladder = self.scenario.ladder
        first_bar = ladder.start if start is None else start.from_bar
        moves = min(moves, ladder.count - 1 - first_bar)
        coeffs = self.plan_coefficients(plan)
        with self.stepper() as stepper:
            if start is None:
                desired = self.move_desired(coeffs[0], 0.0, self.free)
                stepper.hang(self.scenario, dict(zip(self.joints, desired[0], strict=True)),
                             armed={})
                x = self.data.site_xpos[[self.all_sites[f"hand_{s}"]
                                         for s in (self.free, self.support)], 0]
                self.hand_offset = float(x[0] - x[1])
                self.lanes = {self.support: float(x[1])}
                schedule = MoveSchedule(self, stepper, moves, coeffs, frame_rate)
                schedule.begin_first(desired)
            else:
                self._restore(stepper, start)
                schedule = MoveSchedule(self, stepper, moves, coeffs, frame_rate,
                                         base=start.step)
                schedule.begin(start.index, start.free_hand, start.from_bar, start.step,
                               start.time, start.held)
            last = stepper.run(schedule.limit, schedule)
        self.last_events = list(stepper.state.events)
        self.count_steps(stepper)
        self.meter(schedule, start, last)
        self._measure_moves(schedule.log, schedule.sites[:last + 1], schedule.com[:last + 1],
                            list(self.all_sites), seed, schedule.base)
        frames, every = schedule.frames, schedule.frame_every
        return LocomotionResult(
            moves=schedule.log, fell=schedule.fell,
            stop_reason=stepper.failure or schedule.reason or "time limit",
            duration=float(self.data.time),
            frames=np.array(frames) if frames else None,
            frame_times=np.arange(len(frames)) * every * self.dt if frames else None,
            failure=stepper.failure, warnings=list(stepper.warnings), starts=schedule.starts,
            speed_limits={j: float(v) for j, v in zip(self.joints, self.speed_limits,
                                                      strict=True)})

    def metered(self, schedule: MoveSchedule, lo: int, hi: int,
                work: float = 0.0, peak: np.ndarray | None = None) -> tuple[float, np.ndarray]:
        """The servos' positive work (J, added on to `work`) and each joint's largest speed
        (rad/s, beside `peak`) over the run's steps lo .. hi - 1 (`brachi.sim.energy`)."""
        force, velocity = schedule.force[lo:hi], schedule.velocity[lo:hi]
        work = running_sum(work, positive_power(force, velocity, self.damping) * self.dt)
        speed = np.abs(velocity).max(axis=0) if hi > lo else np.zeros(len(self.joints))
        return work, speed if peak is None or peak.size == 0 else np.maximum(peak, speed)

    def meter(self, schedule: MoveSchedule, start: MoveStart | None, last: int) -> None:
        """Each move's work and joint speeds from the move before's sensed catch (move 0 of a
        run from rest: from rest; the first move of a run from a `MoveStart`: what it
        carries, then on) to its own catch, or to the run's last step without one."""
        axes, base = self.scenario.ladder.axes, schedule.base
        for j, move in enumerate(schedule.log):
            move.mass = self.mass
            move.distance = float(axes[move.to_bar][0] - axes[move.from_bar][0])
            if j > 0:
                lo, carried = schedule.log[j - 1].catch_step - base, (0.0, None)
                move.since = schedule.log[j - 1].catch_time
            elif start is not None:
                lo, carried, move.since = 0, (start.work, start.peak), start.since
            else:
                lo, carried = 0, (0.0, None)
            hi = move.catch_step - base if move.catch_step is not None else last
            work, peak = self.metered(schedule, lo, hi, *carried)
            move.positive_work = work
            move.peak_joint_speed = {n: float(v) for n, v in zip(self.joints, peak,
                                                                 strict=True)}

    def snapshot(self, state: GripState, index: int, side: str, from_bar: int, step: int,
                 time: float, held: np.ndarray) -> MoveStart:
        """The `MoveStart` of the simulator as it is now (after a step and its grip check)."""
        model, data = self.model, self.data
        full = np.empty(mujoco.mj_stateSize(model, STATE))
        mujoco.mj_getState(model, data, full, STATE)
        return MoveStart(index=index, free_hand=side, from_bar=from_bar, step=step, time=time,
                         held=held.copy(), hand_offset=self.hand_offset,
                         lanes=dict(self.lanes), state=full,
                         eq_data=model.eq_data[self._eq].copy(),
                         site_xpos=data.site_xpos.copy(), subtree_com=data.subtree_com.copy(),
                         grips=copy.deepcopy(state))

    def _restore(self, stepper: Stepper, start: MoveStart) -> None:
        """The simulator as `start` found it. The kinematics the next record reads are the
        saved ones (after a step MuJoCo's hold the state before it), not recomputed."""
        model, data = self.model, self.data
        mujoco.mj_resetData(model, data)
        mujoco.mj_setState(model, data, start.state, STATE)
        model.eq_data[self._eq] = start.eq_data
        data.site_xpos[:] = start.site_xpos
        data.subtree_com[:] = start.subtree_com
        self.hand_offset, self.lanes = start.hand_offset, dict(start.lanes)
        stepper.state = copy.deepcopy(start.grips)
        stepper.check = GripCheck(model, data, self.grips, stepper.state, armed={})

    def _measure_moves(self, log: list[Move], sites: np.ndarray, com: np.ndarray,
                       names: list[str], seed: int, base: int = 0) -> None:
        """Each move's performance indices, with marker names mirrored for right-hand moves.
        base: the physics step of the first record (a run from a `MoveStart`)."""
        time = (base + np.arange(len(sites))) * self.dt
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
            bar = ladder.axes[move.to_bar]
            # a trial's rule: the approach ends at the catch, or without one at the moment
            # the free hand came nearest the bar within the locomotion coordinators' span
            span = (move.locomotion_time,
                    min(move.locomotion_time + self.window[1] - self.window[0], float(time[-1])))
            if span[1] <= span[0]:
                continue
            hand = f"hand_{move.free_hand}"
            k0 = min(max(int(round(move.release_time / self.dt)) - base, 0), len(sites) - 1)
            # the target point's x: where the free hand stood off the support hand at the
            # first move's hang (mirrored for the other hand), the support hand in its lane
            free_x = float(sites[k0, names.index(hand), 0]) if move.index == 0 else \
                self.lanes[OTHER[move.free_hand]] + (
                    -self.hand_offset if mirror else self.hand_offset)
            move.performance = approach_performance(specs, track, hand, span, bar,
                                                    move.catch_time, free_x)
