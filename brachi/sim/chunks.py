"""The step loop in C: `mujoco.rollout` over chunks of steps between grip events.

`ChunkStepper.run(n, schedule)` computes exactly what `Stepper.run` computes, to the bit,
with the physics of most steps run by `mujoco.rollout` (in C, the GIL released) instead of
one `mj_step` call per step from Python. A chunk runs from the step a schedule reaches to the
next step where the schedule itself acts (`horizon`: a grip it opens, a window that closes).
After a chunk the grip check is evaluated for all its steps at once from the engine's
sensors (`brachi.sim.sensors`), and the first step where anything could happen is found:

- a held grip's low-passed load passing `grip.hold_force` (the same recurrence, exactly);
- an open jaw that could close: `Grips.in_jaw` with every threshold loosened by EPS, so the
  found step is at or before the first true closing;
- a velocity above DIVERGED_SPEED or not finite, or any MuJoCo warning;
- a step in whose geometry a contact is not ruled out, in a chunk rolled out without
  collision detection (below).

Chunks skip MuJoCo's collision detection (`mjDSBL_CONTACT`, about an eighth of a step here)
while `brachi.sim.clearance` shows from the engine's geom sensors that no collidable pair is
within its contact margin: such a step computes the same bits with or without it. Once a
chunk finds a step where a contact is not ruled out, that step and every later one of the
runner's runs have collision detection again (`Rollouts.free`).

At the first step where anything could happen the chunk is rolled back (`mj_setState` of
the whole integration state saved before it), the steps before that step are rolled out
again (the same bits), and the step itself runs in Python as `Stepper.run` runs it:
`mj_step`, the real `GripCheck`, the schedule's `after_step`, the divergence check. A step
the loosened check found that does nothing is only a little time lost. A chunk with a
warning runs again step by step in Python.

A schedule for this loop has, besides `Schedule`'s three methods:

    horizon(i)          the first step after i where its `controls` or `after_step` must run
                        in Python (i + 1: step i itself must)
    block(a, b)         the set-points of steps a .. b - 1, (b - a, nu), as `controls` gives
                        them but with no side effect (no step in (a, b) has one)
    take(a, b, states, sensors)  what `record(k)` (a < k < b) and `after_step(k, None)`
                        (a <= k < b) do, from rollout's states (row k - a: after step k)
                        and sensor data (row k - a: during step k)
    cut(a, sensors)     the first row whose step's `after_step` acts on what only the
                        schedule reads (len(sensors) if none): that step runs in Python
"""

from __future__ import annotations

import threading
from typing import Protocol

import mujoco
import numpy as np
from mujoco import rollout

from brachi.sim.clearance import Clearance
from brachi.sim.grip import NO_BAR
from brachi.sim.robot import SIDES
from brachi.sim.sensors import LINVEL, POS, XAXIS, ZAXIS, block, columns
from brachi.sim.stepper import DIVERGED_SPEED, DIVERGENCE_EVERY, Schedule, Stepper, diverged

EPS = 1e-9  # m, m/s, or a cosine: how far the loosened jaw check reaches past each threshold
MIN_CHUNK = 8  # steps: shorter stretches run in Python (a rollout call has a fixed cost)
OPEN_CHUNK = 512  # steps at most while a jaw could close: a chunk is cut back at a catch
NEAR_CHUNK = 16  # steps at least while a jaw could close (the steps a catch may roll back)
SLOWEST = 0.25  # m/s: the least speed an open grip site is assumed to close in on a bar at
NO_CONTACT = int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
INTEGRATION = mujoco.mjtState.mjSTATE_INTEGRATION
FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS
CONTROL = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_EQ_ACTIVE


class ChunkSchedule(Schedule, Protocol):
    """A caller's side of the chunked step loop (see the module's docstring)."""

    def horizon(self, i: int) -> int: ...

    def block(self, a: int, b: int) -> np.ndarray: ...

    def take(self, a: int, b: int, states: np.ndarray, sensors: np.ndarray) -> None: ...

    def cut(self, a: int, sensors: np.ndarray) -> int: ...


def low_passed(value: float, blend: float, forces: np.ndarray) -> list[float]:
    """A wrist load low-passed over rows of force 3-vectors (N), from `value`: the recurrence
    `GripCheck` and `LoadSense` run a step at a time, in the same floats (each magnitude as
    numpy's 3-vector dot sums the squares, in this order)."""
    f = forces
    magnitude = np.sqrt((f[:, 0] * f[:, 0] + f[:, 1] * f[:, 1]) + f[:, 2] * f[:, 2])
    out: list[float] = []
    keep = out.append
    for m in magnitude.tolist():
        value = value + blend * (m - value)
        keep(value)
    return out


class Rollouts:
    """One model's rollout buffers (`rows` steps at most), made once and reused by every run
    of a `TrialRunner`; not to be shared between threads."""

    def __init__(self, model: mujoco.MjModel, rows: int) -> None:
        self.rollout = rollout.Rollout(nthread=0)  # on the calling thread, the GIL released
        self.nstate = mujoco.mj_stateSize(model, FULLPHYSICS)
        self.init = np.empty((1, self.nstate))
        self.warmstart = np.empty((1, model.nv))
        self.control = np.empty((1, rows, mujoco.mj_stateSize(model, CONTROL)))
        self.states = np.empty((1, rows, self.nstate))
        self.sensors = np.empty((1, rows, model.nsensordata))
        self.saved = np.empty(mujoco.mj_stateSize(model, INTEGRATION))
        self.qpos = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        self.qvel = self.qpos + model.nq  # where qpos and qvel start in a FULLPHYSICS state
        self.rows = rows
        self.clearance = Clearance(model)
        # whether chunks may skip collision detection: until one of a run here touches
        self.free = self.clearance.usable


class _Jaws:
    """The grip check of a chunk's steps, from the sensors; see the module's docstring."""

    def __init__(self, model: mujoco.MjModel, stepper: Stepper) -> None:
        grips = stepper.grips
        self.grips, self.stepper = grips, stepper
        self.pos = {s: block(columns(model, f"{POS}grip_{s}")) for s in SIDES}
        self.xaxis = {s: columns(model, f"{XAXIS}{s}")[0] for s in SIDES}
        self.zaxis = {s: block(columns(model, f"{ZAXIS}{s}")) for s in SIDES}
        self.linvel = {s: block(columns(model, f"{LINVEL}{s}")) for s in SIDES}
        self.force = {s: slice(int(grips.force_adr[s]), int(grips.force_adr[s]) + 3)
                      for s in SIDES}
        spec = grips.spec
        self.half_length = grips.ladder.length / 2 + EPS
        self.reach = spec.reach + EPS
        self.alignment = grips.min_alignment - EPS
        self.speed2 = spec.max_speed ** 2 + EPS
        self.clearance = grips.palm_clearance - EPS

    def clear(self, sensordata: np.ndarray, dt: float) -> int:
        """About how many steps no open jaw can close in, from one step's sensor data: each
        open grip site's distance beyond the reach from the nearest bar it may close on, at
        its speed (at least SLOWEST). Only a guess: a catch inside a longer chunk rolls the
        chunk back, and a chunk's length never changes what it computes."""
        state, armed = self.stepper.state, self.stepper.check.armed
        steps = np.inf
        for side in SIDES:
            if state.holding[side] != NO_BAR or (armed is not None and side not in armed):
                continue
            p, v = sensordata[self.pos[side]], sensordata[self.linvel[side]]
            bars = self._closable(side)
            if not bars:
                continue
            axes = self.grips.bars[bars]
            gap = float(np.hypot(axes[:, 0] - p[1], axes[:, 1] - p[2]).min()) - self.reach
            steps = min(steps, gap / (max(float(np.sqrt(v @ v)), SLOWEST) * dt))
        return int(min(steps, OPEN_CHUNK)) if np.isfinite(steps) else OPEN_CHUNK

    def _closable(self, side: str) -> list[int]:
        """The bars side's open jaw may close on: not the one it let go of, and the armed
        one only when the controller arms it."""
        state, armed = self.stepper.state, self.stepper.check.armed
        return [b for b in range(len(self.grips.bars)) if b != state.released[side]
                and (armed is None or armed[side] == b)]

    def first(self, sensors: np.ndarray) -> tuple[int, dict[str, list[float]]]:
        """The first row where a grip could change (len(sensors) if none), and each held
        side's load after each row up to it (the check's exact recurrence)."""
        check, state = self.stepper.check, self.stepper.state
        k = len(sensors)
        loads: dict[str, list[float]] = {}
        for side in SIDES:
            if state.holding[side] == NO_BAR:
                if check.armed is not None and side not in check.armed:
                    continue
                k = min(k, self._closing(sensors[:k], side))
        for side in SIDES:
            if state.holding[side] != NO_BAR:
                loads[side], k = self._loads(sensors[:k], side, check.blend, check.limit)
        return k, loads

    def _closing(self, rows: np.ndarray, side: str) -> int:
        """The first row where side's open jaw could close on a bar (len(rows) if none)."""
        p, v, z = rows[:, self.pos[side]], rows[:, self.linvel[side]], rows[:, self.zaxis[side]]
        near = ((np.abs(p[:, 0]) <= self.half_length)
                & (np.abs(rows[:, self.xaxis[side]]) >= self.alignment)
                & (np.einsum("ij,ij->i", v, v) <= self.speed2))
        could = np.zeros(len(rows), dtype=bool)
        # a bar farther than the reach from every row's grip site cannot be closed on
        lo_y, hi_y = p[:, 1].min() - self.reach, p[:, 1].max() + self.reach
        lo_z, hi_z = p[:, 2].min() - self.reach, p[:, 2].max() + self.reach
        for y, zb in self.grips.bars[self._closable(side)]:
            if not (lo_y <= y <= hi_y and lo_z <= zb <= hi_z):
                continue
            oy, oz = y - p[:, 1], zb - p[:, 2]
            could |= (near & (np.hypot(oy, oz) <= self.reach)
                      & (oy * z[:, 1] + oz * z[:, 2] >= self.clearance)
                      & (oy * v[:, 1] + oz * v[:, 2] <= EPS))
        hits = np.flatnonzero(could)
        return int(hits[0]) if hits.size else len(rows)

    def _loads(self, rows: np.ndarray, side: str, blend: float,
               limit: float) -> tuple[list[float], int]:
        """`GripCheck`'s load recurrence over the rows; the row where it first passes the
        limit cuts the chunk there (len(rows) if none)."""
        out = low_passed(self.stepper.state.load[side], blend, rows[:, self.force[side]])
        if out and max(out) > limit:
            over = next(j for j, value in enumerate(out) if value > limit)
            return out[:over], over
        return out, len(rows)


class ChunkStepper(Stepper):
    """`Stepper` with its steps run by `mujoco.rollout` in chunks; `run` needs a
    `ChunkSchedule` and gives what `Stepper.run` gives, to the bit."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, grips,
                 buffers: Rollouts) -> None:
        super().__init__(model, data, grips)
        self.buffers = buffers
        self.rolled = 0  # steps rolled out in C (rolled back ones included)
        self.rolled_free = 0  # of them, steps rolled out without collision detection
        self.paused = False
        self.abandon: threading.Event | None = None  # set: stop at the next chunk, failed
        self._jaws = _Jaws(model, self)

    def run(self, n: int, schedule: ChunkSchedule, start: int = 0,
            until: int | None = None) -> int:
        """As `Stepper.run`, from step `start` (0, where this stepper paused, or where a
        restored `brachi.sim.prefix.Prefix` ends); with `until`, the run pauses (`paused`)
        on reaching that step, before recording it."""
        ctrl = self.data.ctrl
        if not self.paused:
            self.stop, self.failure = n, None
        self.paused = False
        python_until = 0  # steps before this one run in Python
        i = start
        while True:
            if i == until:
                self.paused = True
                return i
            schedule.record(i)
            if i >= self.stop or i == n:
                return i
            ctrl[:] = schedule.controls(i)
            # (the horizon first: while it is the next step, the cap is not needed)
            if i < python_until or (end := min(
                    schedule.horizon(i), self.stop, n,
                    n if until is None or until <= i else until)) - i < MIN_CHUNK or (
                    end := min(end, i + self._cap())) - i < MIN_CHUNK:
                if not self._python_step(i, schedule):
                    return i
                i += 1
                continue
            i, python_until = self._chunk(i, end, schedule)
            if i < 0:
                return -i - 1
            if self.abandon is not None and self.abandon.is_set():
                self.failure = "abandoned: nobody needs this trial any more"
                return i

    def _cap(self) -> int:
        """The longest chunk now: while an open jaw could close (a catch cuts a chunk back
        and its steps are run again), about as long as it cannot, between NEAR_CHUNK and
        OPEN_CHUNK; else the buffers' length."""
        armed = self.check.armed
        if any(self.state.holding[s] == NO_BAR and (armed is None or s in armed)
               for s in SIDES):
            return max(NEAR_CHUNK, self._jaws.clear(self.data.sensordata, self.dt))
        return self.buffers.rows

    def _python_step(self, i: int, schedule: Schedule) -> bool:
        """Step i as `Stepper.run` steps it (its record and controls done); False: failed."""
        mujoco.mj_step(self.model, self.data)
        if self.warnings:
            self.failure = f"simulation diverged at t={i * self.dt:.3f} s ({self.warnings[0]})"
            return False
        schedule.after_step(i, self.check())
        if i % DIVERGENCE_EVERY == 0 and diverged(self.data):
            self.failure = f"simulation diverged at t={self.data.time:.3f} s"
            return False
        return True

    def _rollout(self, k: int, free: bool = False) -> None:
        """k steps from data's state; free: with collision detection off (see `_chunk`)."""
        model, data, b = self.model, self.data, self.buffers
        mujoco.mj_getState(model, data, b.init[0], FULLPHYSICS)
        b.warmstart[0] = data.qacc_warmstart
        flags = model.opt.disableflags
        if free:
            model.opt.disableflags = flags | NO_CONTACT
        try:
            b.rollout.rollout([model], [data], b.init, b.control[:, :k],
                              control_spec=int(CONTROL), skip_checks=True, nstep=k,
                              initial_warmstart=b.warmstart, state=b.states[:, :k],
                              sensordata=b.sensors[:, :k])
        finally:
            model.opt.disableflags = flags
        self.rolled += k
        self.rolled_free += k if free else 0

    def _chunk(self, i: int, end: int, schedule: ChunkSchedule) -> tuple[int, int]:
        """Steps i .. end - 1 (step i's record and controls done): the next step to record
        and the first step after the Python ones; the next step negative (-step - 1) when
        step `step` failed.

        Without collision detection until a chunk touches: it is cut at the first step
        whose geometry does not rule every contact out (`brachi.sim.clearance`), that step
        runs in Python with collision detection, and so does every later step of this
        runner's runs (a robot that brushed the floor once will again: no more chunks rolled
        back for it)."""
        model, data, b = self.model, self.data, self.buffers
        free = b.free
        k = end - i
        mujoco.mj_getState(model, data, b.saved, INTEGRATION)
        heard = len(self.warnings)
        control = b.control[0, :k]
        control[0, :model.nu] = data.ctrl
        control[1:, :model.nu] = schedule.block(i + 1, end)
        control[:, model.nu:] = data.eq_active
        self._rollout(k, free)
        states, sensors = b.states[0, :k], b.sensors[0, :k]
        if data.warning.number.any():  # in Python: the warning and all
            self._restore(heard)
            return (i + 1, end) if self._python_step(i, schedule) else (-i - 1, 0)
        first, loads = self._jaws.first(sensors)
        first = min(first, schedule.cut(i, sensors[:first]))
        if free:
            touch = b.clearance.first_touch(sensors[:first])
            if touch < first:
                first, b.free = touch, False
        qvel = states[:first, b.qvel:]
        # (a NaN's row max is NaN and an infinity's is inf: neither is <= DIVERGED_SPEED)
        bad = np.flatnonzero(~(np.abs(qvel).max(axis=1) <= DIVERGED_SPEED))
        python_until = i + first + 1
        if bad.size:  # in Python up to its divergence check
            first = int(bad[0])
            python_until = i + first + DIVERGENCE_EVERY - (i + first) % DIVERGENCE_EVERY + 1
        if first < k:
            self._restore(heard)
            if first > 0:
                self._rollout(first, free)
        if first > 0:
            schedule.take(i, i + first, b.states[0, :first], b.sensors[0, :first])
            for side, values in loads.items():
                if values:
                    self.state.load[side] = values[first - 1]
        elif not self._python_step(i, schedule):
            return -i - 1, 0
        return i + max(first, 1), python_until

    def _restore(self, heard: int) -> None:
        """Back to the state saved before the chunk, its warnings forgotten."""
        mujoco.mj_setState(self.model, self.data, self.buffers.saved, INTEGRATION)
        self.data.warning.number[:] = 0
        del self.warnings[heard:]

