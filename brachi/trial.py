"""One trial: coefficients in; motion, catch and performance indices out.

The compiled model of the Composer task is built once per `TrialRunner` and stepped with
`mujoco.mj_step` directly: desired trajectories are computed up front as one array, so a
physics step costs a copy of 20 set-points, the step, and a cheap grip check. Markers are
recorded only at the physics steps the 60 Hz tracker interpolates between (two per tracker
sample), which gives the tracker exactly the samples a full record would.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import mujoco
import numpy as np
from dm_control import mjcf

from brachi.config.models import BehaviourTree, Scenario
from brachi.control import desired_trajectories
from brachi.measure import indices
from brachi.measure.tracking import Record, Track, sample, sample_times
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR, CatchMeter, GripState
from brachi.sim.robot import HAND_OF, SIDES
from brachi.sim.task import PREFIX, Brachiation, GripCheck, actuated_joints, hang

DIVERGED_SPEED = 50.0  # m/s or rad/s: no joint of this robot moves that fast unless unstable
CATCH_LATE = 0.1  # s after the last coordinator's window a catch still counts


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


def trial_coefficients(scenario: Scenario, tree: BehaviourTree,
                       values: dict[str, float] | None = None) -> dict[str, float]:
    """Every coefficient of the tree: 1, then the scenario's initial values, then `values`."""
    coeffs = dict.fromkeys(tree.coefficient_names(), 1.0)
    coeffs.update(scenario.coefficients)
    coeffs.update(values or {})
    return coeffs


class TrialRunner:
    """Runs trials of one scenario and behaviour tree on one compiled model."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree) -> None:
        self.scenario = scenario
        self.tree = tree
        self.task = Brachiation(scenario)
        self.physics = mjcf.Physics.from_mjcf_model(self.task.root_entity.mjcf_model)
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
        self.limits = self.model.actuator_forcerange.copy()
        self.speed_limits = self.model.actuator_user[:, 0].copy()
        self._dof = self.model.jnt_dofadr[self.model.actuator_trnid[:, 0]]
        self._tracked = tracked_steps(self.times, scenario.tracker.rate).tolist()
        late = np.flatnonzero(self.times > self.window[1] + CATCH_LATE)
        self._window_step = int(late[0]) if late.size else self.n_steps + 1

    def coefficients(self, values: dict[str, float] | None = None) -> dict[str, float]:
        """Every coefficient of the tree: scenario initial values, then `values`."""
        return trial_coefficients(self.scenario, self.tree, values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        """One trial with `values` for the named coefficients (the rest as the scenario says).

        seed drives the tracker noise. keep=True keeps the track and joint histories. A trial
        that diverges (a MuJoCo warning, a non-finite or absurd velocity) stops there with
        `failure` set and every performance index NaN; MuJoCo's warnings are kept in
        `warnings`, never written to stderr or MUJOCO_LOG.TXT.
        """
        with _mujoco_warnings() as warned:
            result = self._run(values, seed, keep, warned)
        result.warnings = list(warned)
        return result

    def _run(self, values: dict[str, float] | None, seed: int, keep: bool,
             warned: list[str]) -> TrialResult:
        coeffs = self.coefficients(values)
        model, data, grips = self.model, self.data, self.grips
        desired = desired_trajectories(self.tree, self.joints, coeffs, self.times)
        posture = dict(zip(self.joints, desired[0], strict=True))
        state = hang(model, data, grips, self.scenario, posture)
        n = self.n_steps
        tracked = self._tracked
        ids, torso = self._site_ids, self._torso
        sites = np.empty((n + 1, len(ids), 3))
        com = np.empty((n + 1, 3))
        steps = np.empty(n + 1, dtype=int)  # the physics step of each recorded sample
        torque = np.empty((n + 1, model.nu))
        actual = np.empty((n + 1, model.nu)) if keep else None
        qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        dof = self._dof
        speed = np.zeros(model.nu)
        release_step = int(round(self.locomotion_start / self.dt))
        catch_step = rear_release_step = None
        stop = n  # the last step recorded: n, rear release + hold, or one after a miss
        failure = None
        hold_steps = int(round(self.scenario.trial.hold / self.dt))
        delay_steps = int(round(self.scenario.grip.release_delay / self.dt))
        check = GripCheck(model, data, grips, state)
        meter: CatchMeter | None = None
        approach_speed = misaligned = None
        ctrl, step, free, support = data.ctrl, mujoco.mj_step, self.free, self.support
        xpos, subtree_com, force = data.site_xpos, data.subtree_com, data.actuator_force
        grip_site = xpos[grips.site[free]]
        bar_y, bar_z = self.target_bar
        nearest = math.inf  # squared distance, m^2, of the free grip site to the target axis
        k = 0  # recorded samples
        i = 0
        for i in range(n + 1):
            if tracked[i] or i >= stop:
                sites[k] = xpos[ids]
                com[k] = subtree_com[torso]
                steps[k] = i
                k += 1
            torque[i] = force
            if keep:
                actual[i] = data.qpos[qadr]
            if i >= stop:
                break
            if i == release_step:
                grips.open(data, state, free, why="release")
                check.changed()
            if i == rear_release_step and state.holding[support] != NO_BAR:
                grips.open(data, state, support, why="release")
                check.changed()
            if catch_step is None:  # after the catch the set-points stay where they were
                ctrl[:] = desired[i]
            step(model, data)
            if warned:  # MuJoCo may have reset the state already: stop before using it
                failure = f"simulation diverged at t={self.times[i]:.3f} s ({warned[0]})"
                break
            np.maximum(speed, np.abs(data.qvel[dof]), out=speed)
            if meter is not None and not meter.done:
                meter.step(data)
            caught = check()
            if catch_step is None and i >= release_step:
                gap = (grip_site[1] - bar_y) ** 2 + (grip_site[2] - bar_z) ** 2
                if gap < nearest:
                    nearest, approach_speed = gap, grips.speed(model, data, free)
                    misaligned = grips.misalignment(data, free)
            if caught == free and catch_step is None and i >= release_step:
                catch_step = i + 1
                rear_release_step = catch_step + delay_steps
                stop = min(n, rear_release_step + hold_steps)
                ctrl[:] = desired[catch_step]
                meter = CatchMeter(model, grips, free)
            if i % 25 == 0 and _diverged(data):
                failure = f"simulation diverged at t={data.time:.3f} s"
                break  # the state after step i was not recorded
            if catch_step is None and (i >= self._window_step or (
                    check.none_held and i > release_step)):
                stop = i + 1  # the window closed without a catch, or it fell: a legitimate
                # miss whose indices are still measured
        last = i  # a failure ends the loop early: its samples are then not used
        result = self._result(coeffs, desired, steps[:k], sites[:k], com[:k],
                              torque[:last + 1], actual, state, catch_step, failure, seed,
                              keep, last)
        result.closest_approach = math.sqrt(nearest) if math.isfinite(nearest) else None
        result.approach_speed, result.approach_misalignment = approach_speed, misaligned
        if meter is not None:
            result.catch_work, result.catch_peak_force = meter.work, meter.peak_force
        result.peak_joint_speed = {j: float(v) for j, v in zip(self.joints, speed, strict=True)}
        return result

    def _result(self, coeffs, desired, steps, sites, com, torque, actual, state: GripState,
                catch_step, failure, seed, keep, last) -> TrialResult:
        time = self.times[:last + 1]
        target = self.scenario.ladder.target
        caught = catch_step is not None and any(
            e[1] == "close" and e[2] == self.free and e[3] == target for e in state.events)
        rear_open = [e[0] for e in state.events if e[1] != "close" and e[2] == self.support]
        held = bool(caught and state.holding[self.free] == target
                    and state.holding[self.support] == NO_BAR and failure is None and rear_open
                    and time[-1] >= rear_open[-1] + self.scenario.trial.hold - 1e-9)
        catch_time = float(time[catch_step]) if catch_step is not None else None
        release_time = float(self.locomotion_start)
        perf: dict[str, float]
        if failure is None and np.all(np.isfinite(sites)):
            record = Record(time=self.times[steps], sites=dict(
                zip(self.markers, sites.transpose(1, 0, 2), strict=True)), com=com)
            rng = np.random.default_rng(seed)
            track = sample(record, self.markers, rate=self.scenario.tracker.rate,
                           noise=self.scenario.tracker.noise, rng=rng, cog_model=self.cog)
            # the approach ends at the grasping moment: the catch, or without one the
            # moment the free hand came nearest the target bar (where a catch would be)
            grasp = catch_time if catch_time is not None else indices.grasp_moment(
                track, f"hand_{self.free}", (self.window[0], min(self.window[1], float(
                    time[-1]))), self.target_bar)
            window = (self.window[0], grasp)
            free_x = float(sites[0, self.markers.index(f"hand_{self.free}"), 0])
            target_point = (free_x, *self.target_bar)
            perf = indices.evaluate(self.scenario.indices, track, window, grasp,
                                    self.target_bar, target_point)
        else:
            track = None
            perf = {name: float("nan") for name in self.scenario.indices}
        errs = indices.errors(self.scenario.indices, perf)
        peak = np.nanmax(np.abs(torque), axis=0)
        return TrialResult(
            coefficients={k: float(v) for k, v in coeffs.items()},
            caught=bool(caught), held=held, catch_time=catch_time,
            release_time=release_time,
            bar_to_bar=(catch_time - release_time) if catch_time is not None else None,
            performance=perf, errors=errs,
            within_tolerance=indices.within_tolerance(self.scenario.indices, perf),
            cost=indices.cost(self.scenario.indices, perf),
            peak_torque={j: float(v) for j, v in zip(self.joints, peak, strict=True)},
            failure=failure, events=list(state.events),
            track=track if keep else None,
            desired=desired[:last + 1] if keep else None,
            actual=actual[:last + 1] if keep else None,
            torque=torque if keep else None,
        )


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


def _diverged(data: mujoco.MjData) -> bool:
    return (not np.all(np.isfinite(data.qacc))) or float(np.max(np.abs(data.qvel))) > \
        DIVERGED_SPEED or data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0


@contextmanager
def _mujoco_warnings() -> Iterator[list[str]]:
    """MuJoCo's warnings during the block, collected into a list (MuJoCo's own handler would
    write MUJOCO_LOG.TXT into the working folder); the previous handler is restored after."""
    previous = mujoco.get_mju_user_warning()
    collected: list[str] = []
    mujoco.set_mju_user_warning(collected.append)
    try:
        yield collected
    finally:
        mujoco.set_mju_user_warning(previous)
