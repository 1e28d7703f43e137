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
from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import mjcf

from brachi.config.models import BehaviourTree, Scenario
from brachi.control import SetPoints, resolve_coefficients
from brachi.engine.approach import approach_performance, tracked_steps, trial_performance
from brachi.engine.result import TrialResult
from brachi.engine.schedule import NEAR_TIE, TrialSchedule
from brachi.measure import indices
from brachi.measure.targets import first_move
from brachi.sim.chunks import ChunkStepper, Rollouts
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR, Grips, GripState
from brachi.sim.prefix import Prefix, fingerprint
from brachi.sim.robot import HAND_OF, SIDES
from brachi.sim.sensors import COM, FORCE, LINVEL, POS, XAXIS, block, columns, site_columns
from brachi.sim.stepper import Stepper
from brachi.sim.task import PREFIX, Brachiation, actuated_joints

__all__ = ["CATCH_LATE", "ENGINES", "NEAR_TIE", "TrialColumns", "TrialResult", "TrialRunner",
           "TrialSchedule", "approach_performance", "tracked_steps"]

CATCH_LATE = 0.1  # s after the last coordinator's window a catch still counts
ENGINES = ("c", "python")  # mujoco.rollout in chunks; one mj_step call a step


@dataclass(frozen=True)
class TrialColumns:
    """Where the C engine finds what a trial records (`brachi.sim.sensors`): columns of
    rollout's sensor rows (site: markers, com: the torso's subtree, force: the actuators',
    free_pos, free_vel, free_x: the free grip site's position, velocity and x axis) and of
    its state rows (qpos, qvel: the actuated joints'). One block of columns is a slice: a
    view of rollout's rows, not a copy."""

    site: np.ndarray
    com: slice | np.ndarray
    force: slice | np.ndarray
    free_pos: slice | np.ndarray
    free_vel: slice | np.ndarray
    free_x: int
    qpos: slice | np.ndarray
    qvel: slice | np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel, markers: list[str], free: str,
           dof: np.ndarray) -> TrialColumns:
        qpos = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        return cls(
            site=site_columns(model, POS, markers), com=block(columns(model, COM)),
            force=block(np.concatenate([
                columns(model, f"{FORCE}{a.name.removeprefix(PREFIX)}")
                for a in (model.actuator(i) for i in range(model.nu))])),
            free_pos=block(columns(model, f"{POS}grip_{free}")),
            free_vel=block(columns(model, f"{LINVEL}{free}")),
            free_x=int(columns(model, f"{XAXIS}{free}")[0]),
            qpos=block(qpos + model.jnt_qposadr[model.actuator_trnid[:, 0]]),
            qvel=block(qpos + model.nq + dof))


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
        scenario = first_move(scenario)  # the targets of its first move's gap and rise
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
        self.site_ids = [self.model.site(f"{PREFIX}{n}").id for n in self.markers]
        self.torso = self.model.body(f"{PREFIX}torso").id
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
        self.dof = self.model.jnt_dofadr[self.model.actuator_trnid[:, 0]]
        self.tracked = tracked_steps(self.times, scenario.tracker.rate).tolist()
        late = np.flatnonzero(self.times > self.window[1] + CATCH_LATE)
        self.window_step = int(late[0]) if late.size else self.n_steps + 1
        self.tracked_at = np.flatnonzero(self.tracked)
        self.dof_index = block(self.dof)  # the actuated dofs in qvel: a slice, a view
        self.cols = TrialColumns.of(self.model, self.markers, self.free, self.dof)
        self._rollouts: Rollouts | None = None
        self._prefix: list[Prefix | None] = [None]  # shared with this runner's clones
        self.reuse_prefix = True  # the C engine starts a trial from the last one's release
        self.on_prefix: Callable[[], None] | None = None  # told when a release state is kept
        self.abandon: threading.Event | None = None  # set: the C engine stops the trial
        self.steps_in_c = self.steps_reused = 0  # of the last trial
        self.steps_free = 0  # of steps_in_c, those without collision detection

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
        self.count_steps(stepper)
        return result

    def count_steps(self, stepper: Stepper) -> None:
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
            track, perf = trial_performance(self, schedule.steps[:k], sites,
                                            schedule.com[:k], catch_time, float(time[-1]), seed)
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
