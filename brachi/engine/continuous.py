"""Continuous locomotion: move after move along the ladder, arms swapping roles.

Move 0 is the behaviour tree as a single trial runs it. When the catching arm's wrist
force/torque sensor reads the body's load (not the simulator's contact state), the controller
freezes its set-points, lets the rear hand go `continuous.release_delay` later, and starts the next
move: the latter half of the preliminary swing serves as the secondary swing (the tree from
`continuous.secondary_from` on), then locomotion, with left and right joints swapped. Each
move blends from the frozen set-points into the tree's over `continuous.blend` seconds.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from brachi.config.models import BehaviourTree, IndexSpec, Scenario
from brachi.control import desired_trajectories
from brachi.measure.tracking import Record, sample
from brachi.sim.chunks import low_passed
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR, CatchMeter, GripState
from brachi.sim.robot import SIDES
from brachi.sim.sensors import LINVEL, POS, columns, site_columns
from brachi.sim.stepper import LoadSense, Stepper
from brachi.sim.task import PREFIX, GripCheck
from brachi.engine.trial import NEAR_TIE, TrialRunner, approach_performance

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


STATE = mujoco.mjtState.mjSTATE_INTEGRATION


class ContinuousRunner(TrialRunner):
    """Runs several moves in a row on one compiled model (the ladder must be long enough)."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree, engine: str = "c") -> None:
        super().__init__(scenario, tree, engine=engine)
        self.mirror = np.array([self.joints.index(mirrored(j)) for j in self.joints])
        spec = scenario.continuous
        self.secondary_from = (spec.secondary_from if spec.secondary_from is not None
                               else 0.5 * self.locomotion_start)
        self.blend = spec.blend
        self._all_sites = {n: self.model.site(f"{PREFIX}{n}").id for n in
                           sorted({*self.markers, *(mirrored(m) for m in self.markers)})}
        other = {"left": "right", "right": "left"}[scenario.robot.free_hand]
        self.hand_offset = 0.0  # m along x from the support hand to the free one, at the hang
        # m: the x each hand holds the bars at: the support hand's at the hang, the free
        # hand's where move 0 caught. A later move aims the free hand at its lane, not at
        # where the other hand happens to be, so a small error per move does not add up.
        self.lanes: dict[str, float] = {}
        self.cog_mirror = cog_model(self.model, other, prefix=PREFIX)
        self._eq = np.array([i for side in sorted(self.grips.eq) for i in self.grips.eq[side]])
        model = self.model  # where the C engine's sensors and states hold what a move reads
        self._all_cols = site_columns(model, POS, list(self._all_sites))
        self._grip_cols = {s: columns(model, f"{POS}grip_{s}") for s in SIDES}
        self._speed_cols = {s: columns(model, f"{LINVEL}{s}") for s in SIDES}
        self._wrist_cols = {s: np.arange(self.grips.force_adr[s], self.grips.force_adr[s] + 3)
                            for s in SIDES}
        qpos = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        self._state_qpos = slice(qpos, qpos + model.nq)

    def _move_desired(self, coeffs: dict[str, float], tau0: float, side: str) -> np.ndarray:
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
                desired = self._move_desired(coeffs[0], 0.0, self.free)
                stepper.hang(self.scenario, dict(zip(self.joints, desired[0], strict=True)),
                             armed={})
                x = self.data.site_xpos[[self._all_sites[f"hand_{s}"]
                                         for s in (self.free, self.support)], 0]
                self.hand_offset = float(x[0] - x[1])
                self.lanes = {self.support: float(x[1])}
                schedule = _MoveSchedule(self, stepper, moves, coeffs, frame_rate)
                schedule.begin_first(desired)
            else:
                self._restore(stepper, start)
                schedule = _MoveSchedule(self, stepper, moves, coeffs, frame_rate,
                                         base=start.step)
                schedule.begin(start.index, start.free_hand, start.from_bar, start.step,
                               start.time, start.held)
            last = stepper.run(schedule.limit, schedule)
        self.last_events = list(stepper.state.events)
        self._count_steps(stepper)
        self._measure_moves(schedule.log, schedule.sites[:last + 1], schedule.com[:last + 1],
                            list(self._all_sites), seed, schedule.base)
        frames, every = schedule.frames, schedule.frame_every
        return LocomotionResult(
            moves=schedule.log, fell=schedule.fell,
            stop_reason=stepper.failure or schedule.reason or "time limit",
            duration=float(self.data.time),
            frames=np.array(frames) if frames else None,
            frame_times=np.arange(len(frames)) * every * self.dt if frames else None,
            failure=stepper.failure, warnings=list(stepper.warnings), starts=schedule.starts)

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


class _MoveSchedule:
    """Continuous locomotion's side of the step loop: which set-points each step takes (the
    move's table, blended from the frozen ones; frozen from the sensed catch on), when each
    hand lets go, when a move starts, misses or the run ends. Steps are counted from the run
    at rest (`base` + the loop's step), so a run from a `MoveStart` times everything as the
    run it came from."""

    def __init__(self, runner: ContinuousRunner, stepper: Stepper, moves: int,
                 coeffs: list[dict[str, float]], frame_rate: float, base: int = 0) -> None:
        scenario, dt = runner.scenario, runner.dt
        self.runner, self.stepper, self.moves, self.base = runner, stepper, moves, base
        self.data, self.state, self.coeffs = runner.data, stepper.state, coeffs
        self.sense = LoadSense(runner.model, runner.grips)
        delay = scenario.continuous.release_delay
        self.delay_steps = int(round((scenario.grip.release_delay if delay is None
                                      else delay) / dt))
        self.hold_steps = int(round(scenario.trial.hold / dt))
        self.blend_steps = max(1, int(round(runner.blend / dt)))
        self.log: list[Move] = []
        self.starts: list[MoveStart] = []
        self.held: np.ndarray | None = None
        self.rear_release: int | None = None
        self.fell, self.reason = False, ""
        self.ids = list(runner._all_sites.values())
        per_move = runner.tree.end - runner.secondary_from + self.delay_steps * dt + 0.5
        self.limit = int(math.ceil(((runner.tree.end if base == 0 else 0.0)
                                    + moves * per_move + 1.0) / dt))
        self.sites = np.empty((self.limit + 1, len(self.ids), 3))
        self.com = np.empty((self.limit + 1, 3))
        self.frame_every = int(round(1.0 / (frame_rate * dt))) if frame_rate > 0 else 0
        self.frames: list[np.ndarray] = []

    def begin_first(self, desired: np.ndarray) -> None:
        """Move 0: the behaviour tree from t = 0, as a trial runs it."""
        runner = self.runner
        self.move = Move(0, runner.free, runner.scenario.ladder.start,
                         runner.scenario.ladder.start + 1, release_time=runner.locomotion_start,
                         locomotion_time=runner.locomotion_start)
        self.log.append(self.move)
        self.side, self.tau0, self.desired, self.start = runner.free, 0.0, desired, 0
        self.blend_from = desired[0].copy()
        self.meter: CatchMeter | None = None

    def begin(self, index: int, side: str, from_bar: int, step: int, t: float,
              held: np.ndarray) -> None:
        """Move `index` from step `step` (s `t`): the secondary swing, blended from `held`."""
        runner = self.runner
        self.side, self.tau0 = side, runner.secondary_from
        values = self.coeffs[min(len(self.log), len(self.coeffs) - 1)]
        self.desired = runner._move_desired(values, self.tau0, side)
        self.start, self.blend_from, self.held = step, held, None
        self.sense.reset()
        self.meter = None
        self.move = Move(index, side, from_bar, from_bar + 1, release_time=t,
                         locomotion_time=t + runner.locomotion_start - self.tau0)
        self.log.append(self.move)

    def record(self, i: int) -> None:
        data = self.data
        self.sites[i] = data.site_xpos[self.ids]
        self.com[i] = data.subtree_com[self.runner._torso]
        if self.frame_every and i % self.frame_every == 0:
            self.frames.append(data.qpos.copy())

    def controls(self, i: int) -> np.ndarray:
        runner, move, side = self.runner, self.move, self.side
        k = self.base + i - self.start  # steps into this move's set-point table
        locomotion = k >= int(round((runner.locomotion_start - self.tau0) / runner.dt))
        if move.index == 0 and locomotion and \
                self.state.holding[side] == runner.scenario.ladder.start:
            self.stepper.open(side)
        self.stepper.check.armed = {side: move.to_bar} if locomotion and self.held is None \
            else {}
        if self.held is not None:
            return self.held
        if locomotion:
            self._approach(side, move)
        w = min(1.0, k / self.blend_steps) if move.index > 0 else 1.0
        w = w * w * (3 - 2 * w)  # smoothstep from the held set-points
        desired = self.desired
        return (1 - w) * self.blend_from + w * desired[min(k, len(desired) - 1)]

    def _approach(self, side: str, move: Move) -> None:
        """The free grip site's least distance to the bar it reaches for, and its speed."""
        grips = self.runner.grips
        site = self.data.site_xpos[grips.site[side]]
        y, z = grips.bars[move.to_bar]
        gap = math.hypot(site[1] - y, site[2] - z)
        if move.closest_approach is None or gap < move.closest_approach:
            move.closest_approach = gap
            move.approach_speed = grips.speed(self.runner.model, self.data, side)

    def after_step(self, i: int, caught: str | None) -> None:
        runner, move, side, stepper = self.runner, self.move, self.side, self.stepper
        a = self.base + i  # the step since the run began at rest
        t = (a + 1) * runner.dt
        if caught == side and self.meter is None:  # the jaw closed: what the catch does
            self.meter = CatchMeter(runner.model, runner.grips, side)
        elif self.meter is not None and not self.meter.done:
            self.meter.step(self.data)
            move.catch_work, move.catch_peak_force = self.meter.work, self.meter.peak_force
        if self.held is None and self.state.holding[side] == move.to_bar and \
                self.sense(self.data, side):  # the catching arm's sensor: it carries the body
            move.catch_time, move.caught = t, True
            self.held = self.data.ctrl.copy()
            if move.index == 0:
                runner.lanes[side] = float(self.data.site_xpos[runner._all_sites[
                    f"hand_{side}"]][0])
            self.rear_release = a + 1 + self.delay_steps
        if stepper.none_held:
            self.fell, self.reason, stepper.stop = True, f"fell at t={t:.2f} s", i + 1
        elif self.held is None and \
                self.tau0 + (a - self.start) * runner.dt > runner.tree.end + 0.1:
            self.reason = f"move {move.index} missed bar {move.to_bar}"
            stepper.stop = i + 1
        elif a + 1 == self.rear_release:
            self._next_move(i, t)

    # -- the chunked loop's side (`brachi.sim.chunks.ChunkSchedule`) ---------------------
    def horizon(self, i: int) -> int:
        """The first step after i where `controls` or `after_step` acts: the locomotion's
        start (move 0's release, the jaw armed), the step whose after_step finds a miss or
        lets the rear hand go (that step itself in Python); i + 1 while the catch is metered
        or nothing is held."""
        if (self.meter is not None and not self.meter.done) or self.stepper.none_held:
            return i + 1
        ends = [self.limit]
        start = self.start + self._locomotion_steps() - self.base
        if start > i:
            ends.append(start)
        acting = [self.rear_release - self.base - 1] if self.rear_release is not None else []
        if self.held is None:
            acting.append(self._miss_step(i))
        ends += [k if k > i else i + 1 for k in acting]
        return max(min(ends), i + 1)

    def _locomotion_steps(self) -> int:
        """Steps into a move's set-point table where its locomotion starts (`controls`)."""
        runner = self.runner
        return int(round((runner.locomotion_start - self.tau0) / runner.dt))

    def _miss_step(self, i: int) -> int:
        """The first step from i whose after_step finds the bar missed, by the same sums."""
        runner = self.runner
        limit, dt = runner.tree.end + 0.1, runner.dt
        k = max(i, int((limit - self.tau0) / dt) + self.start - self.base - 2)
        while not self.tau0 + (self.base + k - self.start) * dt > limit:
            k += 1
        return k

    def block(self, a: int, b: int) -> np.ndarray:
        """`controls` of steps a .. b - 1, none of which opens a grip or changes the arming."""
        if self.held is not None:
            return self.held
        k = self.base + np.arange(a, b) - self.start
        w = (np.minimum(1.0, k / self.blend_steps) if self.move.index > 0
             else np.ones(len(k)))
        w = w * w * (3 - 2 * w)
        desired = self.desired[np.minimum(k, len(self.desired) - 1)]
        return (1 - w)[:, None] * self.blend_from + w[:, None] * desired

    def cut(self, a: int, sensors: np.ndarray) -> int:
        """The first row where the catching arm's sensor reads the body's load."""
        if not self._sensing():
            return len(sensors)
        over = np.flatnonzero(np.array(self._sensed(sensors)) > self.sense.threshold)
        return int(over[0]) if over.size else len(sensors)

    def take(self, a: int, b: int, states: np.ndarray, sensors: np.ndarray) -> None:
        """`record` and `controls` of steps a + 1 .. b - 1 and `after_step` of a .. b - 1,
        from rollout's states and sensor data (row k - a: after and during step k)."""
        runner = self.runner
        if b - a > 1:
            before = sensors[:b - a - 1]  # what step k reads before it was computed in k - 1
            self.sites[a + 1:b] = before[:, runner._all_cols]
            self.com[a + 1:b] = before[:, runner._com_cols]
            every = self.frame_every
            if every:
                for k in range(a + 1 + (-(a + 1)) % every, b, every):
                    self.frames.append(states[k - a - 1, runner._state_qpos].copy())
            start = max(a + 1, self.start + self._locomotion_steps() - self.base)
            if self.held is None and start < b:
                self._approach_rows(before[start - a - 1:])
        if self._sensing():
            self.sense.load = self._sensed(sensors[:b - a])[-1]

    def _sensing(self) -> bool:
        """Whether after_step reads the catching arm's sensor: the jaw closed on the bar."""
        return self.held is None and self.state.holding[self.side] == self.move.to_bar

    def _sensed(self, rows: np.ndarray) -> list[float]:
        """`LoadSense`'s low-passed load after each row, by its recurrence."""
        return low_passed(self.sense.load, self.sense.blend,
                          rows[:, self.runner._wrist_cols[self.side]])

    def _approach_rows(self, rows: np.ndarray) -> None:
        """`_approach` over these rows: math.hypot's distance, recomputed where np.hypot's is
        within NEAR_TIE of the rows' least, the first least row kept."""
        runner, move = self.runner, self.move
        y, z = runner.grips.bars[move.to_bar]
        pos = rows[:, runner._grip_cols[self.side]]
        rough = np.hypot(pos[:, 1] - y, pos[:, 2] - z)
        least = rough.min()
        for r in np.flatnonzero(rough <= least * (1 + NEAR_TIE)):
            gap = math.hypot(pos[r, 1] - y, pos[r, 2] - z)
            if move.closest_approach is None or gap < move.closest_approach:
                move.closest_approach = gap
                move.approach_speed = float(np.linalg.norm(
                    rows[r, runner._speed_cols[self.side]]))

    def _next_move(self, i: int, t: float) -> None:
        """The rear hand lets go; the next move starts, or the run hangs on a hold and ends.
        Either way the next move's start is kept."""
        runner, move, stepper = self.runner, self.move, self.stepper
        self.rear_release = None
        other = OTHER[self.side]
        if self.state.holding[other] != NO_BAR:
            stepper.open(other)
        a = self.base + i + 1
        self.starts.append(runner.snapshot(self.state, move.index + 1, other, move.to_bar, a,
                                           t, self.held))
        if len(self.log) == self.moves:  # hang on from the last bar to show it holds
            stepper.stop, self.reason = i + 1 + self.hold_steps, f"{self.moves} moves done"
            return
        self.begin(move.index + 1, other, move.to_bar, a, t, self.held)


def mirror_flips(spec: IndexSpec) -> bool:
    """Whether the left/right mirror image of a motion has this index's sign flipped."""
    return (spec.kind == "angle" and "x" in spec.axes) or (
        spec.kind == "deviation" and spec.axes == "x")


def mirror_spec(spec: IndexSpec) -> IndexSpec:
    """The index of the left/right mirror image: a mirror across x = 0 swaps the sides'
    markers, flips x components (a reference's too) and the sense of angles in planes
    containing x (not of a normal_angle: a line angle, it keeps its value)."""
    of = [mirrored(o) for o in spec.of] if isinstance(spec.of, list) else mirrored(spec.of)
    update: dict = {"of": of}
    if spec.kind in ("angle", "normal_angle") and "x" in spec.axes:
        x, y, z = spec.reference
        update["reference"] = [-x, y, z]
    if mirror_flips(spec):
        update["target"] = -spec.target
    return spec.model_copy(update=update)


__all__ = ["ContinuousRunner", "Move", "MoveStart", "LocomotionResult", "mirror_flips",
           "mirror_spec", "mirrored"]
