"""At learn time: re-run the first and the final trial, save what the figures need.

The report is built from the run folder alone; this is the one place where the report side
touches the simulator. Trials are deterministic (same coefficients and seed, same numbers),
so re-running trial i with its recorded coefficients and seed reproduces it; the re-run's
performance is compared with the recorded one and the outcome is written down.

Writes into RUN_DIR/states/:
- ``first.npz``, ``final.npz``: one trial each (see `trial_arrays` for the arrays);
- ``strobe.npz``: rendered frames of the final trial, its times and the empty scene (only
  when a GL context could be made);
- ``states.json``: which trials these are, whether they reproduced, the joints the learned
  coefficients drive, and what was skipped and why.

(`brachi.runs.folder.RunFolder` writes them.)
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.control import joint_sources
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.learning.session import trial_seed
from brachi.report import render
from brachi.runs import RunFolder
from brachi.sim.robot import HAND_OF

STROBE_FRAMES = 8  # frames in the stroboscopic figure
AFTER_CATCH = 0.5  # s shown after the catch: the robot hanging from the target bar
SKY = (236, 239, 243)  # RGB of the background where nothing was drawn


def final_entry(trials: Sequence[dict]) -> dict:
    """The last evaluation of the current coefficients (the learned trial on success)."""
    current = [t for t in trials if t.get("role") == "current"]
    return current[-1] if current else trials[-1]


def learned_joints(tree: BehaviourTree, joints: Sequence[str],
                   learned: Sequence[str]) -> dict[str, list[str]]:
    """Joint -> ['coordinator/behaviour', ...] of the behaviours a learned coefficient scales
    or moves, for every joint such a behaviour drives (actuator order)."""
    def is_learned(cname: str, bname: str) -> bool:
        beh = tree.coordinators[cname].behaviours[bname]
        return bool(set(learned) & {*beh.amplitude, *([beh.timing] if beh.timing else [])})

    out: dict[str, list[str]] = {}
    for joint, sources in joint_sources(tree, joints).items():
        names = [f"{c}/{b}" for c, b in sources if is_learned(c, b)]
        if names:
            out[joint] = names
    return out


def run_recorded(runner: TrialRunner, entry: dict, seed: int) -> tuple[TrialResult,
                                                                        np.ndarray, np.ndarray]:
    """Re-run a trial of result.json's `trials`, keeping histories and the full state.

    Returns (result, times (Q,) s, qpos (Q, nq)): the state before each physics step, read
    through MuJoCo's control callback, which observes and changes nothing.
    """
    states: dict[float, np.ndarray] = {}

    def observe(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        states[round(float(data.time), 9)] = data.qpos.copy()  # last call at a time wins

    previous = mujoco.get_mjcb_control()  # process-wide: put back whatever was there
    mujoco.set_mjcb_control(observe)
    try:
        result = runner.run(entry["coefficients"], seed=trial_seed(seed, entry["index"]),
                            keep=True)
    finally:
        mujoco.set_mjcb_control(previous)
    times = np.array(sorted(states))
    return result, times, np.array([states[t] for t in times])


def trial_arrays(runner: TrialRunner, result: TrialResult, index: int, seed: int,
                 times: np.ndarray, qpos: np.ndarray) -> dict[str, Any]:
    """One trial's arrays (s, m, rad, N m), as its npz file holds them, in that order.

    time (T,); set_point (T, nu): what the servos were given (held at the catch, as the
    controller does); planned (T, nu): the desired trajectory without that hold; actual (T, nu)
    joint angles; torque (T, nu) actuator torques; torque_limit (nu, 2); joints (nu,);
    track_time (K,), track_names (P,), track_points (P, K, 3): what the tracker saw (cog is the
    estimate, com the true centre of mass); qpos_time (K,), qpos (K, nq): the full state
    nearest each tracker sample; catch_time, release_time (nan when none); index, seed.
    """
    n = len(result.actual)
    time = runner.times[:n]
    planned = result.desired[:n]
    set_point = planned.copy()
    if result.catch_time is not None:
        k = int(round(result.catch_time / runner.dt))
        set_point[k:] = planned[min(k, n - 1)]
    track = result.track
    if track is None:  # the trial failed before the tracker saw anything
        track_time, names, points = np.zeros(0), np.array([], dtype=str), np.zeros((0, 0, 3))
    else:
        track_time = np.asarray(track.time)
        names = np.array(list(track.points))
        points = np.stack([track.points[p] for p in track.points])
    near = np.clip(np.searchsorted(times, track_time), 0, len(times) - 1)
    earlier = np.clip(near - 1, 0, len(times) - 1)
    pick = np.where(np.abs(times[earlier] - track_time) <= np.abs(times[near] - track_time),
                    earlier, near)
    return {"time": time, "set_point": set_point, "planned": planned,
            "actual": result.actual[:n], "torque": result.torque[:n],
            "torque_limit": runner.limits, "joints": np.array(runner.joints),
            "track_time": track_time, "track_names": names, "track_points": points,
            "qpos_time": times[pick], "qpos": qpos[pick],
            "catch_time": np.nan if result.catch_time is None else result.catch_time,
            "release_time": np.nan if result.release_time is None else result.release_time,
            "index": index, "seed": seed}


def _same(a: Any, b: Any) -> bool:
    """Equal, counting NaN equal to NaN (a failed index is NaN in both)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    return a == b


def reproduction(entry: dict, result: TrialResult) -> dict[str, Any]:
    """Whether a re-run gave exactly the recorded trial's numbers; the differences if not."""
    summary = result.summary()
    diffs = {}
    for key in ("performance", "error"):
        for name, value in entry[key].items():
            if not _same(value, summary[key].get(name)):
                diffs[f"{key}.{name}"] = [value, summary[key].get(name)]
    for key in ("caught", "held", "catch_time"):
        if not _same(entry[key], summary[key]):
            diffs[key] = [entry[key], summary[key]]
    return {"exact": not diffs, "differences": diffs}


def strobe_times(release: float, catch: float | None, end: float,
                 n: int = STROBE_FRAMES) -> np.ndarray:
    """Frame times (s): from the release to the catch, then one hanging from the target bar;
    from the release to the trial's end when nothing was caught."""
    if catch is None:
        return np.linspace(release, end, n)
    return np.append(np.linspace(release, catch, n - 1), min(catch + AFTER_CATCH, end))


def render_strobe(runner: TrialRunner, scenario: Scenario, times: np.ndarray,
                  qpos: np.ndarray, frame_times: np.ndarray) -> dict[str, np.ndarray]:
    """Render the states nearest `frame_times` from the side: the strobe's arrays (frames,
    background, times), as its npz file holds them.

    Raises render.RenderUnavailable without GL.
    """
    pick = [int(np.argmin(np.abs(times - t))) for t in frame_times]
    model = copy.copy(runner.model)  # view-only changes stay off the runner's model
    for name in ("rail_l", "rail_r"):  # the near rail would hide the bars from the side
        model.geom_rgba[model.geom(name).id, 3] = 0.0
    ladder = scenario.ladder
    (y0, z0), (y1, z1) = ladder.axes[ladder.start], ladder.axes[ladder.target]
    extent = 1.7  # m of height in view
    distance = 10.0  # m: far and narrow, nearly an orthographic side view
    model.vis.global_.fovy = math.degrees(2 * math.atan(extent / 2 / distance))
    lookat = (0.0, 0.5 * (y0 + y1), 0.5 * (z0 + z1) - 0.62)
    frames, background = render.render_frames(model, qpos[pick],
                                              render.side_camera(lookat, distance))
    for image in (*frames, background):
        image[np.all(image == 0, axis=-1)] = SKY
    return {"frames": frames, "background": background, "times": times[pick]}


def capture(run_dir: Path, scenario: Scenario, tree: BehaviourTree, trials: Sequence[dict],
            runner: TrialRunner | None = None) -> dict[str, Any]:
    """Re-run the first and final trials of a learn run, render the final one, save it all.

    trials: result.json's ``trials``. Returns what states.json holds.
    """
    if not trials:
        raise ValueError("the run has no trials to capture")
    runner = runner or TrialRunner(scenario, tree)
    folder = RunFolder(run_dir)
    info: dict[str, Any] = {
        "free_hand": f"hand_{HAND_OF[scenario.robot.free_hand]}",
        "learned_joints": learned_joints(tree, runner.joints, scenario.learning.coefficients),
        "locomotion_start": runner.locomotion_start,
        "trials": {}, "skipped": {},
    }
    final = final_entry(trials)
    for label, entry in (("first", trials[0]), ("final", final)):
        result, times, qpos = run_recorded(runner, entry, scenario.seed)
        file = folder.write_arrays(label, **trial_arrays(
            runner, result, entry["index"], trial_seed(scenario.seed, entry["index"]), times,
            qpos))
        info["trials"][label] = {"index": entry["index"], "step": entry["step"],
                                 "file": file, **reproduction(entry, result)}
        if label == "final":
            frame_times = strobe_times(runner.locomotion_start, result.catch_time,
                                       float(times[-1]))
            try:
                strobe = render_strobe(runner, scenario, times, qpos, frame_times)
                info["strobe"] = {"file": folder.write_arrays("strobe", **strobe),
                                  "frames": len(frame_times)}
            except render.RenderUnavailable as err:
                info["skipped"]["strobe"] = str(err)
    folder.write_states(info)
    return info
