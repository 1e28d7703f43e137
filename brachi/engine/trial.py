"""One trial: coefficients in; motion, catch and performance indices out.

The compiled model of the Composer task is built once per `TrialRunner`. The desired
trajectories are computed up front as one array; the default engine ("c",
`brachi.sim.chunks`) steps the physics with `mujoco.rollout` in chunks between grip events
and reads what the trial records from sensors, the "python" engine (`brachi.sim.stepper`)
calls `mj_step` once per step with the grip check after each: both give the same result to
the bit. Markers are recorded only at the physics steps the 60 Hz tracker interpolates
between (two per tracker sample), which gives the tracker exactly the samples a full record
would.
"""

from __future__ import annotations

import copy
import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np
from dm_control import mjcf

from brachi.config.models import BehaviourTree, Scenario
from brachi.control import SetPoints, resolve_coefficients
from brachi.measure import indices
from brachi.measure.tracking import Record, Track, sample, sample_times
from brachi.sim.chunks import ChunkStepper, Rollouts
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR, CatchMeter, Grips, GripState
from brachi.sim.prefix import Prefix, fingerprint
from brachi.sim.robot import HAND_OF, SIDES
from brachi.sim.sensors import COM, FORCE, LINVEL, POS, XAXIS, block, columns, site_columns
from brachi.sim.stepper import Stepper
from brachi.sim.task import PREFIX, Brachiation, actuated_joints

CATCH_LATE = 0.1  # s after the last coordinator's window a catch still counts
ENGINES = ("c", "python")  # mujoco.rollout in chunks; one mj_step call a step
NEAR_TIE = 1e-9  # relative: squared distances this close to a chunk's least are recomputed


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


class TrialRunner:
    """Runs trials of one scenario and behaviour tree on one compiled model: its own, or a
    Composer environment's `task` and `physics` (`brachi.envs.episode` steps a trial that way).
    engine: "c" or "python" (see the module's docstring); `clone()` gives a runner for
    another thread."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree, task: Brachiation | None = None,
                 physics: mjcf.Physics | None = None, engine: str = "c") -> None:
        if engine not in ENGINES:
            raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        self.engine = engine
        self.scenario = scenario
        self.tree = tree
        self.task = Brachiation(scenario) if task is None else task
        self.physics = (mjcf.Physics.from_mjcf_model(self.task.root_entity.mjcf_model)
                        if physics is None else physics)
        self.model: mujoco.MjModel = self.physics.model.ptr
        self.data: mujoco.MjData = self.physics.data.ptr
        self.grips = self.task.grips(self.physics)
        self.joints = actuated_joints(self.model)
        self.free = HAND_OF[scenario.robot.free_hand]
        self.support = next(s for s in SIDES if s != self.free)
        self.markers = list(scenario.tracker.markers)
        for name in (f"hand_{self.free}",):
            if name not in self.markers:
                self.markers.append(name)
        self._site_ids = [self.model.site(f"{PREFIX}{n}").id for n in self.markers]
        self._torso = self.model.body(f"{PREFIX}torso").id
        self.cog = cog_model(self.model, scenario.robot.free_hand, prefix=PREFIX)
        windows = tree.windows()
        self.locomotion_start = next(
            tree.coordinators[c].start for c in tree.coordinators
            if tree.coordinators[c].release == "free hand"
        )
        self.window = (self.locomotion_start, windows[list(windows)[-1]][1])
        ladder = scenario.ladder
        self.target_bar = tuple(float(v) for v in self.grips.bars[ladder.target])
        self.dt = self.model.opt.timestep
        self.n_steps = int(math.ceil((self.window[1] + CATCH_LATE + scenario.grip.release_delay
                                      + scenario.trial.hold) / self.dt))
        self.times = np.arange(self.n_steps + 1) * self.dt
        self.set_points = SetPoints(tree, self.joints, self.times)  # coefficients -> desired
        self.limits = self.model.actuator_forcerange.copy()
        self.speed_limits = self.model.actuator_user[:, 0].copy()
        self._dof = self.model.jnt_dofadr[self.model.actuator_trnid[:, 0]]
        self._tracked = tracked_steps(self.times, scenario.tracker.rate).tolist()
        late = np.flatnonzero(self.times > self.window[1] + CATCH_LATE)
        self._window_step = int(late[0]) if late.size else self.n_steps + 1
        self._tracked_at = np.flatnonzero(self._tracked)
        self._sensor_columns()
        self._rollouts: Rollouts | None = None
        self._prefix: list[Prefix | None] = [None]  # shared with this runner's clones
        self.reuse_prefix = True  # the C engine starts a trial from the last one's release
        self.on_prefix: Callable[[], None] | None = None  # told when a release state is kept
        self.abandon: threading.Event | None = None  # set: the C engine stops the trial
        self.steps_in_c = self.steps_reused = 0  # of the last trial
        self.steps_free = 0  # of steps_in_c, those without collision detection

    def _sensor_columns(self) -> None:
        """Where the C engine finds what the trial records (`brachi.sim.sensors`)."""
        model = self.model
        self._site_cols = site_columns(model, POS, self.markers)
        # one block of columns is a slice: a view of rollout's rows, not a copy
        self._com_cols = block(columns(model, COM))
        self._force_cols = block(np.concatenate([
            columns(model, f"{FORCE}{a.name.removeprefix(PREFIX)}")
            for a in (model.actuator(i) for i in range(model.nu))]))
        self._free_pos = block(columns(model, f"{POS}grip_{self.free}"))
        self._free_vel = block(columns(model, f"{LINVEL}{self.free}"))
        self._free_x = int(columns(model, f"{XAXIS}{self.free}")[0])
        qpos = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        self._qpos_cols = block(qpos + self.model.jnt_qposadr[self.model.actuator_trnid[:, 0]])
        self._qvel_cols = block(qpos + model.nq + self._dof)
        self._dof_index = block(self._dof)  # the actuated dofs in qvel: a slice, a view

    @property
    def starts_warm(self) -> bool:
        """Whether a trial here may start from a kept release state (`brachi.sim.prefix`):
        the C engine with `reuse_prefix`."""
        return self.engine == "c" and self.reuse_prefix

    def clone(self) -> TrialRunner:
        """A runner of the same trials on its own copy of the compiled model and data (a grip
        writes the model's eq_data): one for each thread that runs trials. It shares the
        kept release state: a `Prefix` is only read once made, and checked before use."""
        twin = copy.copy(self)
        twin.physics = self.physics.copy(share_model=False)
        twin.model, twin.data = twin.physics.model.ptr, twin.physics.data.ptr
        twin.grips = Grips(twin.model, PREFIX, self.scenario.ladder, self.scenario.grip)
        twin._rollouts = None  # its own buffers; the kept first steps are shared (read only)
        return twin

    def coefficients(self, *values: dict[str, float] | None) -> dict[str, float]:
        """Every coefficient of the tree: 1, the scenario's initial values, then each of
        `values` in turn."""
        return resolve_coefficients(self.scenario, self.tree, *values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        """One trial with `values` for the named coefficients (the rest as the scenario says).

        seed drives the tracker noise. keep=True keeps the track and joint histories. A trial
        that diverges (a MuJoCo warning, a non-finite or absurd velocity) stops there with
        `failure` set and every performance index NaN; MuJoCo's warnings are kept in
        `warnings`, never written to stderr or MUJOCO_LOG.TXT.
        """
        coeffs = self.coefficients(values)
        desired = self.set_points(coeffs)
        stepper = self.stepper()
        with stepper:
            state = stepper.hang(self.scenario, dict(zip(self.joints, desired[0], strict=True)))
            schedule = TrialSchedule(self, stepper, desired, keep)
            if self.engine == "c":
                last = self._run_c(stepper, schedule, desired, keep)
            else:  # a failure ends it early: its samples are then not used
                last = stepper.run(self.n_steps, schedule)
        result = self.measure(coeffs, desired, schedule, state, stepper.failure, seed, keep,
                              last)
        result.warnings = list(stepper.warnings)
        self._count_steps(stepper)
        return result

    def _count_steps(self, stepper: Stepper) -> None:
        """steps_in_c (rolled back ones too) and steps_free of the run `stepper` just made
        (0 for the Python loop)."""
        self.steps_in_c = getattr(stepper, "rolled", 0)
        self.steps_free = getattr(stepper, "rolled_free", 0)

    def stepper(self) -> Stepper:
        """A step loop on this runner's model for one run: the engine's (see the module's
        docstring); the C engine's chunks are at most a trial long."""
        if self.engine == "python":
            return Stepper(self.model, self.data, self.grips)
        if self._rollouts is None:
            self._rollouts = Rollouts(self.model, self.n_steps)
        stepper = ChunkStepper(self.model, self.data, self.grips, self._rollouts)
        stepper.abandon = self.abandon
        return stepper

    def _run_c(self, stepper: ChunkStepper, schedule: TrialSchedule, desired: np.ndarray,
               keep: bool) -> int:
        """The C engine's run, from the previous trial's state at the free hand's release when
        everything up to it is the same (`brachi.sim.prefix`), else from the start, kept;
        every step simulated while MuJoCo's control callback is set (a recording)."""
        n, release = self.n_steps, schedule.release_step
        self.steps_reused = 0
        if not self.reuse_prefix or not 0 < release < n or mujoco.get_mjcb_control():
            return stepper.run(n, schedule)  # (a control callback watches every step)
        model_bytes = fingerprint(self.model)
        prefix = self._prefix[0]
        if prefix is not None and prefix.matches(model_bytes, desired) and (
                not keep or prefix.schedule["actual"] is not None):
            prefix.restore(stepper, schedule)
            self.steps_reused = release
            return stepper.run(n, schedule, start=release)
        last = stepper.run(n, schedule, until=release)
        if not stepper.paused:
            return last
        self._prefix[0] = Prefix.save(release, model_bytes, desired, stepper, schedule)
        if self.on_prefix is not None:
            self.on_prefix()
        return stepper.run(n, schedule, start=release)

    def measure(self, coeffs, desired, schedule: TrialSchedule, state: GripState, failure,
                seed, keep, last) -> TrialResult:
        """The trial's result from its schedule after step `last` (recorded) with
        set-points `desired`; seed drives the tracker noise."""
        time = self.times[:last + 1]
        target = self.scenario.ladder.target
        catch_step = schedule.catch_step
        caught = catch_step is not None and any(
            e[1] == "close" and e[2] == self.free and e[3] == target for e in state.events)
        rear_open = [e[0] for e in state.events if e[1] != "close" and e[2] == self.support]
        held = bool(caught and state.holding[self.free] == target
                    and state.holding[self.support] == NO_BAR and failure is None and rear_open
                    and time[-1] >= rear_open[-1] + self.scenario.trial.hold - 1e-9)
        catch_time = float(time[catch_step]) if catch_step is not None else None
        release_time = float(self.locomotion_start)
        k = schedule.k
        sites = schedule.sites[:k]
        if failure is None and np.all(np.isfinite(sites)):
            track, perf = self._performance(schedule.steps[:k], sites, schedule.com[:k],
                                            catch_time, float(time[-1]), seed)
        else:
            track = None
            perf = {name: float("nan") for name in self.scenario.indices}
        torque = schedule.torque[:last + 1]
        peak = np.nanmax(np.abs(torque), axis=0)
        result = TrialResult(
            coefficients={k: float(v) for k, v in coeffs.items()},
            caught=bool(caught), held=held, catch_time=catch_time,
            release_time=release_time,
            bar_to_bar=(catch_time - release_time) if catch_time is not None else None,
            performance=perf, errors=indices.errors(self.scenario.indices, perf),
            within_tolerance=indices.within_tolerance(self.scenario.indices, perf),
            cost=indices.cost(self.scenario.indices, perf),
            peak_torque={j: float(v) for j, v in zip(self.joints, peak, strict=True)},
            failure=failure, events=list(state.events),
            track=track if keep else None,
            desired=desired[:last + 1] if keep else None,
            actual=schedule.actual[:last + 1] if keep else None,
            torque=torque if keep else None,
        )
        schedule.approach(result)
        return result

    def _performance(self, steps: np.ndarray, sites: np.ndarray, com: np.ndarray,
                     catch_time: float | None, end: float,
                     seed: int) -> tuple[Track, dict[str, float]]:
        """The track of the recorded samples and the performance indices measured on it."""
        record = Record(time=self.times[steps], sites=dict(
            zip(self.markers, sites.transpose(1, 0, 2), strict=True)), com=com)
        rng = np.random.default_rng(seed)
        track = sample(record, self.markers, rate=self.scenario.tracker.rate,
                       noise=self.scenario.tracker.noise, rng=rng, cog_model=self.cog,
                       cutoff=self.scenario.tracker.filter)
        free_x = float(sites[0, self.markers.index(f"hand_{self.free}"), 0])
        return track, approach_performance(
            self.scenario.indices, track, f"hand_{self.free}",
            (self.window[0], min(self.window[1], end)), self.target_bar, catch_time, free_x)


class TrialSchedule:
    """A trial's side of the step loop: the free hand lets go at the locomotion start; a
    catch by the free hand's jaw freezes the set-points, the rear hand lets go
    `grip.release_delay` later and the trial stops `trial.hold` after that; without a catch
    it stops one step after the window closes or the robot falls. Records the markers at
    the tracked steps, the torques at every step, and the approach to the target bar."""

    def __init__(self, runner: TrialRunner, stepper: Stepper, desired: np.ndarray,
                 keep: bool) -> None:
        model, data, n = runner.model, runner.data, runner.n_steps
        self.runner, self.stepper, self.desired = runner, stepper, desired
        self.data, self.state, self.grips = data, stepper.state, runner.grips
        self.sites = np.empty((n + 1, len(runner._site_ids), 3))
        self.com = np.empty((n + 1, 3))
        self.steps = np.empty(n + 1, dtype=int)  # the physics step of each recorded sample
        self.torque = np.empty((n + 1, model.nu))
        self.actual = np.empty((n + 1, model.nu)) if keep else None
        self.qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        self.speed = np.zeros(model.nu)
        # MjData's arrays, taken once (each attribute access makes a new view)
        self.qvel, self.dof = data.qvel, runner._dof_index
        self.site_xpos, self.subtree_com = data.site_xpos, data.subtree_com
        self.actuator_force = data.actuator_force
        self.k = 0  # recorded samples
        self.release_step = int(round(runner.locomotion_start / runner.dt))
        self.catch_step: int | None = None
        self.rear_release_step: int | None = None
        self.hold_steps = int(round(runner.scenario.trial.hold / runner.dt))
        self.delay_steps = int(round(runner.scenario.grip.release_delay / runner.dt))
        self.meter: CatchMeter | None = None
        self.approach_speed = self.misaligned = None
        self.grip_site = data.site_xpos[runner.grips.site[runner.free]]
        self.nearest = math.inf  # squared distance, m^2, of the free grip site to the target

    def record(self, i: int) -> None:
        runner, data = self.runner, self.data
        if runner._tracked[i] or i >= self.stepper.stop:
            k = self.k
            self.sites[k] = self.site_xpos[runner._site_ids]
            self.com[k] = self.subtree_com[runner._torso]
            self.steps[k] = i
            self.k = k + 1
        self.torque[i] = self.actuator_force
        if self.actual is not None:
            self.actual[i] = data.qpos[self.qadr]

    def controls(self, i: int) -> np.ndarray:
        if i == self.release_step:
            self.stepper.open(self.runner.free)
        support = self.runner.support
        if i == self.rear_release_step and self.state.holding[support] != NO_BAR:
            self.stepper.open(support)
        # after the catch the set-points stay where they were
        return self.desired[i if self.catch_step is None else self.catch_step]

    def after_step(self, i: int, caught: str | None) -> None:
        runner, data = self.runner, self.data
        np.maximum(self.speed, np.abs(self.qvel[self.dof]), out=self.speed)
        if self.meter is not None and not self.meter.done:
            self.meter.step(data)
        if self.catch_step is not None or i < self.release_step:
            return
        grip_site, (bar_y, bar_z) = self.grip_site, runner.target_bar
        gap = (grip_site[1] - bar_y) ** 2 + (grip_site[2] - bar_z) ** 2
        if gap < self.nearest:
            self.nearest, self.approach_speed = gap, self.grips.speed(runner.model, data,
                                                                      runner.free)
            self.misaligned = self.grips.misalignment(data, runner.free)
        if caught == runner.free:
            self.catch_step = i + 1
            self.rear_release_step = self.catch_step + self.delay_steps
            self.stepper.stop = min(runner.n_steps, self.rear_release_step + self.hold_steps)
            self.meter = CatchMeter(runner.model, self.grips, runner.free)
        elif i >= runner._window_step or (self.stepper.none_held and i > self.release_step):
            self.stepper.stop = i + 1  # the window closed without a catch, or it fell: a
            # legitimate miss whose indices are still measured

    # -- the chunked loop's side (`brachi.sim.chunks.ChunkSchedule`) ---------------------
    def horizon(self, i: int) -> int:
        """The first step after i where `controls` opens a grip or `after_step` stops the
        trial without a grip event; i + 1 while the catch is metered or nothing is held."""
        if (self.meter is not None and not self.meter.done) or self.stepper.none_held:
            return i + 1
        ends = [self.runner.n_steps]
        ends += [s for s in (self.release_step, self.rear_release_step) if s is not None and s > i]
        if self.catch_step is None:
            ends.append(self.runner._window_step + 1)
        return max(min(ends), i + 1)

    def block(self, a: int, b: int) -> np.ndarray:
        return self.desired[a:b] if self.catch_step is None else self.desired[self.catch_step]

    def cut(self, a: int, sensors: np.ndarray) -> int:
        return len(sensors)  # every step of a trial that acts is a horizon or a grip event

    def take(self, a: int, b: int, states: np.ndarray, sensors: np.ndarray) -> None:
        """`record` and `after_step` of steps a .. b - 1 with no grip event, from rollout's
        states and sensor data (row k - a: after and during step k)."""
        runner = self.runner
        if b - a > 1:
            before = sensors[:b - a - 1]  # what step k's record reads was computed in k - 1
            self.torque[a + 1:b] = before[:, runner._force_cols]
            if self.actual is not None:
                self.actual[a + 1:b] = states[:b - a - 1, runner._qpos_cols]
            at = runner._tracked_at
            ks = at[np.searchsorted(at, a + 1):np.searchsorted(at, b)]
            if ks.size:
                k, rows = self.k, before[ks - a - 1]
                self.sites[k:k + ks.size] = rows[:, runner._site_cols]
                self.com[k:k + ks.size] = rows[:, runner._com_cols]
                self.steps[k:k + ks.size] = ks
                self.k = k + ks.size
        np.maximum(self.speed, np.abs(states[:, runner._qvel_cols]).max(axis=0), out=self.speed)
        lo = max(a, self.release_step)
        if self.catch_step is not None or lo >= b:
            return
        self._nearest(sensors[lo - a:])
        if b - 1 >= runner._window_step:
            self.stepper.stop = b

    def _nearest(self, rows: np.ndarray) -> None:
        """after_step's approach update over these sensor rows: a squared distance the same
        to the bit as the loop's (its `**` is C pow), at the first row where it is least."""
        runner = self.runner
        bar_y, bar_z = runner.target_bar
        pos = rows[:, runner._free_pos]
        dy, dz = pos[:, 1] - bar_y, pos[:, 2] - bar_z
        rough = dy * dy + dz * dz  # within an ulp or two of the loop's
        least = rough.min()
        for r in np.flatnonzero(rough <= least * (1 + NEAR_TIE)):
            gap = (pos[r, 1] - bar_y) ** 2 + (pos[r, 2] - bar_z) ** 2
            if gap < self.nearest:
                self.nearest = gap
                self.approach_speed = float(np.linalg.norm(rows[r, runner._free_vel]))
                self.misaligned = math.acos(min(1.0, abs(float(rows[r, runner._free_x]))))

    # -- a trial's first steps kept for the next (`brachi.sim.prefix`) ------------------
    def save_prefix(self) -> dict:
        """What this schedule recorded so far (paused before the release, nothing caught)."""
        k, i = self.k, self.release_step
        return {"k": k, "sites": self.sites[:k].copy(), "com": self.com[:k].copy(),
                "steps": self.steps[:k].copy(), "torque": self.torque[:i].copy(),
                "actual": None if self.actual is None else self.actual[:i].copy(),
                "speed": self.speed.copy(), "nearest": self.nearest}

    def load_prefix(self, saved: dict) -> None:
        k, i = saved["k"], self.release_step
        self.k = k
        self.sites[:k], self.com[:k], self.steps[:k] = saved["sites"], saved["com"], saved["steps"]
        self.torque[:i] = saved["torque"]
        if self.actual is not None:
            self.actual[:i] = saved["actual"]
        self.speed[:] = saved["speed"]
        self.nearest = saved["nearest"]

    def approach(self, result: TrialResult) -> None:
        """The approach and catch measures and peak joint speeds, into `result`."""
        nearest = self.nearest
        result.closest_approach = math.sqrt(nearest) if math.isfinite(nearest) else None
        result.approach_speed, result.approach_misalignment = (self.approach_speed,
                                                               self.misaligned)
        if self.meter is not None:
            result.catch_work, result.catch_peak_force = self.meter.work, self.meter.peak_force
        result.peak_joint_speed = {j: float(v) for j, v in
                                   zip(self.runner.joints, self.speed, strict=True)}


def approach_performance(specs: dict, track: Track, hand: str, span: tuple[float, float],
                         bar: tuple[float, float], catch_time: float | None,
                         free_x: float) -> dict[str, float]:
    """The performance indices of one approach of `hand` to `bar` (y, z) over `span` (s).

    The approach ends at the grasping moment: the catch, or without one the moment the free
    hand came nearest the bar within `span` (where a catch would be). free_x: the hand's x at
    its release, the target point's x.
    """
    grasp = catch_time if catch_time is not None else indices.grasp_moment(
        track, hand, span, bar)
    return indices.evaluate(specs, track, (span[0], grasp), grasp, bar, (free_x, *bar))


def tracked_steps(times: np.ndarray, rate: float) -> np.ndarray:
    """Which physics steps (times, s) a tracker sampling at `rate` (Hz) interpolates between:
    for every sample time, the steps just before (or at) and just after it.

    Linear interpolation (`np.interp`) on these steps alone gives exactly the values it gives
    on every step, for a record of any length starting at times[0], provided the record's
    last step is kept too.
    """
    marks = np.zeros(times.size, dtype=bool)
    at = np.searchsorted(times, sample_times(float(times[0]), float(times[-1]), rate),
                         side="right") - 1
    marks[at] = True
    marks[np.minimum(at + 1, times.size - 1)] = True
    return marks
