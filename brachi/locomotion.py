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

import mujoco
import numpy as np

from brachi.config.models import BehaviourTree, IndexSpec, Scenario
from brachi.control import desired_trajectories
from brachi.measure import indices
from brachi.measure.tracking import Record, sample
from brachi.sim.cog_model import cog_model
from brachi.sim.grip import NO_BAR, SLIP_TIME_CONSTANT
from brachi.sim.task import PREFIX, GripCheck, hang
from brachi.trial import TrialRunner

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
    moves: list[Move]
    fell: bool
    stop_reason: str
    duration: float
    frames: np.ndarray | None = None  # (F, nq) qpos at the frame times
    frame_times: np.ndarray | None = None

    @property
    def moves_completed(self) -> int:
        return sum(1 for m in self.moves if m.caught)

    def summary(self) -> dict:
        return {"moves": [m.summary() for m in self.moves],
                "moves_completed": self.moves_completed, "fell": self.fell,
                "stop_reason": self.stop_reason, "duration": self.duration}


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
        """Run up to `moves` moves; stop at a miss or a fall. frame_rate > 0 keeps qpos.

        first: coefficients of move 1; periodic: of the later moves (default: first's).
        """
        ladder = self.scenario.ladder
        moves = min(moves, ladder.count - 1 - ladder.start)
        model, data, grips = self.model, self.data, self.grips
        first_c = self.coefficients(first)
        periodic_c = self.coefficients({**(first or {}), **(periodic or {})})
        side, tau0 = self.free, 0.0
        desired = self._move_desired(first_c, tau0, side)
        state = hang(model, data, grips, self.scenario,
                     dict(zip(self.joints, desired[0], strict=True)))
        check = GripCheck(model, data, grips, state, armed={})
        threshold = grips.catch_threshold(model)
        sensor_blend = min(1.0, self.dt / SLIP_TIME_CONSTANT)
        delay_steps = int(round(self.scenario.grip.release_delay / self.dt))
        hold_steps = int(round(self.scenario.trial.hold / self.dt))
        blend_steps = max(1, int(round(self.blend / self.dt)))
        move = Move(0, side, ladder.start, ladder.start + 1,
                    release_time=self.locomotion_start, locomotion_time=self.locomotion_start)
        log = [move]
        start, held, blend_from, load = 0, None, desired[0].copy(), 0.0
        rear_release = stop = None
        fell, reason = False, ""
        names = list(self._all_sites)
        ids = list(self._all_sites.values())
        per_move = self.tree.end - self.secondary_from + self.scenario.grip.release_delay + 0.5
        limit = int(math.ceil((self.tree.end + moves * per_move + 1.0) / self.dt))
        sites = np.empty((limit + 1, len(ids), 3))
        com = np.empty((limit + 1, 3))
        frame_every = int(round(1.0 / (frame_rate * self.dt))) if frame_rate > 0 else 0
        frames: list[np.ndarray] = []
        last = limit
        for i in range(limit + 1):
            sites[i] = data.site_xpos[ids]
            com[i] = data.subtree_com[self._torso]
            if frame_every and i % frame_every == 0:
                frames.append(data.qpos.copy())
            if i == limit or i == stop:
                last = i
                break
            k = i - start  # steps into this move's set-point table
            locomotion = k >= int(round((self.locomotion_start - tau0) / self.dt))
            if move.index == 0 and locomotion and state.holding[side] == ladder.start:
                grips.open(data, state, side, why="release")
            if held is not None:
                data.ctrl[:] = held
            else:
                w = min(1.0, k / blend_steps) if move.index > 0 else 1.0
                w = w * w * (3 - 2 * w)  # smoothstep from the held set-points
                data.ctrl[:] = (1 - w) * blend_from + w * desired[min(k, len(desired) - 1)]
            mujoco.mj_step(model, data)
            t = (i + 1) * self.dt
            check.armed = {side: move.to_bar} if locomotion and held is None else {}
            check()
            if held is None and state.holding[side] == move.to_bar:
                load += sensor_blend * (grips.load(data, side) - load)
                if load > threshold:  # the catching arm's sensor says it carries the body
                    move.catch_time, move.caught = t, True
                    held = data.ctrl.copy()
                    rear_release = i + 1 + delay_steps
            if all(b == NO_BAR for b in state.holding.values()):
                fell, reason, last = True, f"fell at t={t:.2f} s", i + 1
                break
            if not np.all(np.isfinite(data.qacc)):
                fell, reason, last = True, f"simulation diverged at t={t:.2f} s", i + 1
                break
            if held is None and tau0 + k * self.dt > self.tree.end + 0.1:
                reason, last = f"move {move.index + 1} missed bar {move.to_bar}", i + 1
                break
            if i + 1 != rear_release:
                continue
            rear_release = None
            if state.holding[OTHER[side]] != NO_BAR:
                grips.open(data, state, OTHER[side], why="release")
            if len(log) == moves:  # hang on from the last bar to show it holds
                stop, reason = i + 1 + hold_steps, f"{moves} moves done"
                continue
            side, tau0 = OTHER[side], self.secondary_from
            desired = self._move_desired(periodic_c, tau0, side)
            start, blend_from, held, load = i + 1, held, None, 0.0
            move = Move(len(log), side, move.to_bar, move.to_bar + 1, release_time=t,
                        locomotion_time=t + self.locomotion_start - tau0)
            log.append(move)
        self.last_events = list(state.events)
        self._measure_moves(log, sites[:last + 1], com[:last + 1], names, seed)
        frame_times = np.arange(len(frames)) * frame_every * self.dt if frames else None
        return LocomotionResult(
            moves=log, fell=fell, stop_reason=reason or "time limit", duration=float(data.time),
            frames=np.array(frames) if frames else None, frame_times=frame_times)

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
                           noise=self.scenario.tracker.noise, rng=rng, cog_model=cog)
            bar = (move.to_bar * ladder.spacing, ladder.height)
            # a trial's rule: the approach ends at the catch, or without one at the moment
            # the free hand came nearest the bar within the locomotion coordinators' span
            span = (move.locomotion_time,
                    min(move.locomotion_time + self.window[1] - self.window[0], float(time[-1])))
            if span[1] <= span[0]:
                continue
            hand = f"hand_{move.free_hand}"
            grasp = move.catch_time if move.catch_time is not None else \
                indices.grasp_moment(track, hand, span, bar)
            window = (move.locomotion_time, grasp)
            k0 = int(round(move.release_time / self.dt))
            free_x = float(sites[min(k0, len(sites) - 1), names.index(hand), 0])
            move.performance = indices.evaluate(specs, track, window, grasp, bar,
                                                (free_x, *bar))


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
