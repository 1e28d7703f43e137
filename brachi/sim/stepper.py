"""The one physics step loop of trials and of continuous locomotion.

A `Stepper` owns what every run of the robot on the ladder does at each physics step: it
applies the servo set-points its caller's schedule gives, steps MuJoCo, runs the grip check
(jaws close on bars, slipping grips open, a jaw's trigger is a catch), collects MuJoCo's
warnings and stops at a divergence (a warning, a non-finite acceleration or an absurd
velocity) with the reason in `failure`. What differs between callers lives in the schedule:

    record(i)           the state before step i (also the last state, at the stop step)
    controls(i)         the set-points (one per actuator) for step i
    after_step(i, caught)  after step i and its grip check; caught: the side whose jaw
                        triggered, or None. May open grips (`open`) or set `stop`.

    with Stepper(model, data, grips) as stepper:   # MuJoCo's warnings are collected here
        state = stepper.hang(scenario, posture)
        last = stepper.run(n, schedule)            # the last step recorded
    stepper.failure, stepper.warnings

MuJoCo has one warning handler for the process; while any Stepper is open it is `_dispatch`,
which hands a warning to the Stepper open on the thread that raised it, so trials on several
threads each keep their own warnings.
"""

from __future__ import annotations

import threading
from typing import Protocol

import mujoco
import numpy as np

from brachi.config.models import Scenario
from brachi.sim.grip import SLIP_TIME_CONSTANT, Grips, GripState
from brachi.sim.task import GripCheck, hang

DIVERGED_SPEED = 50.0  # m/s or rad/s: no joint of this robot moves that fast unless unstable
DIVERGENCE_EVERY = 25  # steps between velocity checks (a warning is checked every step)


class Schedule(Protocol):
    """A caller's side of the step loop (see the module's docstring)."""

    def record(self, i: int) -> None: ...

    def controls(self, i: int) -> np.ndarray: ...

    def after_step(self, i: int, caught: str | None) -> None: ...


class Stepper:
    """Steps one compiled model for one run; a context manager that collects MuJoCo's
    warnings (MuJoCo's own handler would write MUJOCO_LOG.TXT into the working folder)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, grips: Grips) -> None:
        self.model, self.data, self.grips = model, data, grips
        self.dt = model.opt.timestep
        self.state = GripState()
        self.check: GripCheck | None = None
        self.stop = 0  # the step at which the run stops: recorded, not stepped
        self.failure: str | None = None
        self.warnings: list[str] = []  # MuJoCo's, in the order it gave them
        self._previous = None

    def __enter__(self) -> Stepper:
        self.warnings = []
        self._previous = getattr(_sink, "collect", None)
        _sink.collect = self.warnings.append
        _Handler.enter()
        return self

    def __exit__(self, *exc) -> None:
        _sink.collect = self._previous
        _Handler.exit()

    def hang(self, scenario: Scenario, posture: dict[str, float],
             armed: dict[str, int] | None = None) -> GripState:
        """Reset to hanging from the start bar (see `sim.task.hang`); armed as `GripCheck`'s."""
        self.state = hang(self.model, self.data, self.grips, scenario, posture)
        self.check = GripCheck(self.model, self.data, self.grips, self.state, armed)
        return self.state

    @property
    def none_held(self) -> bool:
        """Both hands open: the robot fell."""
        return self.check.none_held

    def open(self, side: str, why: str = "release") -> None:
        """Open `side`'s gripper (whether or not it holds a bar)."""
        self.grips.open(self.data, self.state, side, why=why)
        self.check.changed()

    def run(self, n: int, schedule: Schedule) -> int:
        """Steps 0 .. n - 1 at most, stopping early at `stop` or a divergence; returns the
        last step whose state was recorded (at a divergence, the step that diverged: its
        state after the step is not recorded)."""
        model, data, check, step = self.model, self.data, self.check, mujoco.mj_step
        ctrl, warned = data.ctrl, self.warnings
        record, controls, after_step = schedule.record, schedule.controls, schedule.after_step
        self.stop, self.failure = n, None
        i = 0
        for i in range(n + 1):
            record(i)
            if i >= self.stop or i == n:
                break
            ctrl[:] = controls(i)
            step(model, data)
            if warned:  # MuJoCo may have reset the state already: stop before using it
                self.failure = f"simulation diverged at t={i * self.dt:.3f} s ({warned[0]})"
                break
            after_step(i, check())
            if i % DIVERGENCE_EVERY == 0 and diverged(data):
                self.failure = f"simulation diverged at t={data.time:.3f} s"
                break
        return i


_sink = threading.local()  # .collect: the open Stepper's warnings.append, on this thread


def _dispatch(message: str) -> None:
    collect = getattr(_sink, "collect", None)
    if collect is not None:
        collect(message)
    elif _Handler.previous is not None:  # a thread with no Stepper open
        _Handler.previous(message)


class _Handler:
    """MuJoCo's warning handler is `_dispatch` while any Stepper is open, in any thread;
    the one before comes back when the last closes."""

    lock = threading.Lock()
    users = 0
    previous = None

    @classmethod
    def enter(cls) -> None:
        with cls.lock:
            if cls.users == 0:
                cls.previous = mujoco.get_mju_user_warning()
                mujoco.set_mju_user_warning(_dispatch)
            cls.users += 1

    @classmethod
    def exit(cls) -> None:
        with cls.lock:
            cls.users -= 1
            if cls.users == 0:
                mujoco.set_mju_user_warning(cls.previous)
                cls.previous = None


class LoadSense:
    """What a controller can know of a catch: the catching arm's wrist force sensor, low-passed
    over SLIP_TIME_CONSTANT, reads more than `Grips.catch_threshold` (it carries the body)."""

    def __init__(self, model: mujoco.MjModel, grips: Grips) -> None:
        self.grips = grips
        self.threshold = grips.catch_threshold(model)
        self.blend = min(1.0, model.opt.timestep / SLIP_TIME_CONSTANT)
        self.load = 0.0

    def reset(self) -> None:
        self.load = 0.0

    def __call__(self, data: mujoco.MjData, side: str) -> bool:
        """One reading of `side`'s sensor; whether the load now exceeds the threshold."""
        self.load += self.blend * (self.grips.load(data, side) - self.load)
        return self.load > self.threshold


def diverged(data: mujoco.MjData) -> bool:
    """A non-finite acceleration, a velocity beyond DIVERGED_SPEED or MuJoCo's bad-QACC flag."""
    return (not np.all(np.isfinite(data.qacc))) or float(np.max(np.abs(data.qvel))) > \
        DIVERGED_SPEED or data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0
