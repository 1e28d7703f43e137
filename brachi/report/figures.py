"""The report's figures, drawn with matplotlib (Agg, no pyplot state) from a saved `Run`.

Each figure function takes a `Run` and returns a matplotlib `Figure`; `FIGURES` lists them
with what each needs from the run folder. Lengths in m, angles in rad, torques in N m, s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from brachi.config.models import LadderSpec
from brachi.report.move_figures import moves, pace, pace_totals
from brachi.report.plotting import (
    BAD,
    DPI,
    FINAL,
    FIRST,
    GOOD,
    OTHER_BAR,
    TARGET_BAR,
    figure,
    grid,
)
from brachi.report.run import Run, TrialData
from brachi.report.skill_figures import predicted_moves, skills


def _unit(spec: dict) -> str:
    unit = "rad" if spec["kind"] == "angle" else "m"
    scale = float(spec.get("scale", 1.0))
    return unit if scale == 1.0 else f"{unit} / {scale:g}"


def _label(trial: TrialData, run: Run) -> str:
    word = "learned" if trial.label == "final" and run.result.get("success") else trial.label
    catch = (f"caught at {trial.catch_time:.2f} s" if trial.catch_time is not None
             else "missed")
    return f"{word} trial (step {trial.step}, trial {trial.index}, {catch})"


def _events(ax, trial: TrialData) -> None:
    """Release and catch times as vertical lines."""
    if trial.release_time is not None:
        ax.axvline(trial.release_time, color="#999999", lw=0.8, ls=":")
    if trial.catch_time is not None:
        ax.axvline(trial.catch_time, color=TARGET_BAR, lw=0.8, ls=":")


# --------------------------------------------------------------------------- learning


def errors(run: Run) -> Figure:
    """The paper's Figs. 15/18: e = p* - p of each index at every step, with its tolerance."""
    specs = run.scenario["indices"]
    steps = [t["step"] for t in run.current]
    fig = figure(11, 2.6 * math.ceil(len(specs) / 3) + 0.6)
    for ax, (name, spec) in zip(grid(fig, len(specs)), specs.items(), strict=True):
        scale = float(spec.get("scale", 1.0))
        tol = float(spec["tolerance"]) / scale
        e = np.array([t["error"][name] for t in run.current], float) / scale
        ok = [t["within_tolerance"][name] for t in run.current]
        ax.axhspan(-tol, tol, color=GOOD, alpha=0.15, lw=0, label="±tolerance")
        ax.axhline(0.0, color="black", lw=0.6)
        ax.plot(steps, e, color=FINAL, lw=1.5)
        ax.scatter(steps, e, c=[GOOD if k else BAD for k in ok], zorder=3, s=28)
        ax.set_title(f"{name} ({spec['kind']}, target {spec['target']:+g})", fontsize=10)
        ax.set_xlabel("learning step")
        ax.set_ylabel(f"e ({_unit(spec)})")
        ax.set_xticks(steps)
        span = max(np.nanmax(np.abs(e)) if np.isfinite(e).any() else 0.0, tol) * 1.25
        ax.set_ylim(-span, span)
    fig.suptitle("error e = p* - p of each index per learning step (green: within tolerance)")
    return fig


def coefficients(run: Run) -> Figure:
    """The learned coefficients at every step."""
    names = run.scenario["learning"]["coefficients"]
    steps = [t["step"] for t in run.current]
    fig = figure(7, 3.6)
    ax = fig.subplots()
    for name in names:
        ax.plot(steps, [t["coefficients"][name] for t in run.current], marker="o", label=name)
    ax.axhline(1.0, color="black", lw=0.6, ls=":")
    ax.set_xticks(steps)
    ax.set_xlabel("learning step")
    ax.set_ylabel("coefficient (dimensionless)")
    ax.set_title("activation coefficients r(s) per learning step")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    return fig


# --------------------------------------------------------------------------- motion


def _bars(ax, run: Run, view: str) -> None:
    """The bars next to the move (the start bar's neighbours to the target's)."""
    ladder = run.scenario["ladder"]
    spec = LadderSpec.model_validate(ladder)
    reach = float(run.scenario["grip"]["reach"])
    lo, hi = sorted((spec.start, spec.target))
    for i in range(max(0, lo - 1), min(spec.count, hi + 2)):
        y, z = spec.axes[i]
        colour = TARGET_BAR if i == ladder["target"] else OTHER_BAR
        if view == "yz":
            ax.add_patch(Circle((y, z), ladder["radius"], color=colour, zorder=4))
            if i == ladder["target"]:
                ax.add_patch(Circle((y, z), reach, fill=False, ls="--",
                                    color=colour, lw=0.8, label=f"grip reach {reach:g} m"))
        else:
            ax.axvline(y, color=colour, lw=2.5 if i == ladder["target"] else 1.2, zorder=1)


def trajectory(run: Run) -> Figure:
    """The free hand from release to the trial's end: side view (yz) and top view (xy), for
    the first and the final trial, with the bars (the target bar in orange)."""
    hand = run.states["free_hand"]
    fig = figure(11, 4.6)
    side, top = fig.subplots(1, 2)
    for trial, colour in ((run.trials["first"], FIRST), (run.trials["final"], FINAL)):
        t = trial.arrays["track_time"]
        if t.size == 0:
            continue
        p = trial.point(hand)
        keep = t >= (trial.release_time or 0.0) - 1e-9
        side.plot(p[keep, 1], p[keep, 2], color=colour, lw=1.6, label=_label(trial, run))
        top.plot(p[keep, 1], p[keep, 0], color=colour, lw=1.6)
        if trial.catch_time is not None:
            k = int(np.argmin(np.abs(t - trial.catch_time)))
            side.plot(p[k, 1], p[k, 2], marker="*", ms=12, color=colour, zorder=5)
            top.plot(p[k, 1], p[k, 0], marker="*", ms=12, color=colour, zorder=5)
    _bars(side, run, "yz")
    _bars(top, run, "xy")
    side.set_aspect("equal", adjustable="datalim")
    side.set_xlabel("y (m), direction of travel")
    side.set_ylabel("z (m)")
    side.set_title(f"side view (yz) of the free hand {hand}")
    side.legend(fontsize=8, loc="lower left")
    top.set_xlabel("y (m), direction of travel")
    top.set_ylabel("x (m), along the bars")
    top.set_title("top view (xy); vertical lines: bars")
    for ax in (side, top):
        ax.grid(alpha=0.3)
    fig.suptitle("free-hand trajectory from the release (star: the catch)")
    return fig


def cog(run: Run) -> Figure:
    """The tracker's centre-of-gravity estimate against the simulator's true centre of mass."""
    trial = run.trials["final"]
    t = trial.arrays["track_time"]
    est, true = trial.point("cog"), trial.point("com")
    fig = figure(11, 3.6)
    axes = fig.subplots(1, 3)
    for ax, k, name in ((axes[0], 1, "y"), (axes[1], 2, "z")):
        ax.plot(t, true[:, k], color="black", lw=1.4, label="true COM (simulator)")
        ax.plot(t, est[:, k], color=FINAL, lw=1.2, ls="--", label="COG estimate (tracker)")
        ax.set_ylabel(f"{name} (m)")
    gap = 1000.0 * np.linalg.norm(est - true, axis=1)
    axes[2].plot(t, gap, color=BAD, lw=1.2)
    axes[2].set_ylabel("|estimate - true| (mm)")
    for ax in axes:
        _events(ax, trial)
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"centre of gravity, {_label(trial, run)}; dotted: release, catch")
    return fig


def _joint_panels(run: Run, draw: Callable, title: str) -> Figure:
    trial = run.trials["final"]
    joints = [str(j) for j in trial.arrays["joints"]]
    chosen = [j for j in joints if j in run.states["learned_joints"]]
    fig = figure(11, 2.4 * math.ceil(len(chosen) / 3) + 0.6)
    t = trial.arrays["time"]
    axes = grid(fig, len(chosen))
    for ax, joint in zip(axes, chosen, strict=True):
        draw(ax, t, trial, joints.index(joint))
        _events(ax, trial)
        behaviours = ", ".join(b.split("/")[-1] for b in run.states["learned_joints"][joint])
        ax.set_title(f"{joint} ({behaviours})", fontsize=9)
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    if axes and axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{title}, {_label(trial, run)}; dotted: release, catch")
    return fig


def angles(run: Run) -> Figure:
    """Set-point against actual angle of every joint a learned behaviour drives."""
    def draw(ax, t, trial, j):
        ax.plot(t, trial.arrays["set_point"][:, j], color="black", lw=1.0, ls="--",
                label="desired")
        ax.plot(t, trial.arrays["actual"][:, j], color=FINAL, lw=1.2, label="actual")
        ax.set_ylabel("angle (rad)")
    return _joint_panels(run, draw, "desired (servo set-point) and actual joint angles")


def torques(run: Run) -> Figure:
    """Actuator torque against its limit for every joint a learned behaviour drives."""
    def draw(ax, t, trial, j):
        lo, hi = trial.arrays["torque_limit"][j]
        torque = trial.arrays["torque"][:, j]
        ax.plot(t, torque, color=FINAL, lw=1.0)
        for limit in (lo, hi):
            ax.axhline(limit, color=BAD, lw=1.0, ls="--")
        peak = float(np.max(np.abs(torque)))
        ax.text(0.02, 0.04, f"peak {peak:.1f} of {max(abs(lo), abs(hi)):.0f} N m",
                transform=ax.transAxes, fontsize=7)
        ax.set_ylabel("torque (N m)")
    return _joint_panels(run, draw, "actuator torque and its limit (red)")


# --------------------------------------------------------------------------- rendered


def composite(frames: np.ndarray, background: np.ndarray, threshold: int = 12,
              faint: float = 0.35) -> np.ndarray:
    """A stroboscopic photograph: every frame's robot over the empty scene, later on top.

    A pixel belongs to the robot where a frame differs from the background by more than
    `threshold` (0-255) in some channel; earlier frames are blended fainter (from `faint` up
    to 1). frames (F, H, W, 3), background (H, W, 3), uint8.
    """
    out = background.astype(float)
    n = len(frames)
    for i, frame in enumerate(frames):
        alpha = 1.0 if n == 1 else faint + (1.0 - faint) * i / (n - 1)
        mask = np.any(np.abs(frame.astype(int) - background.astype(int)) > threshold, axis=-1)
        out[mask] = (1 - alpha) * out[mask] + alpha * frame[mask]
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def _times_text(times: np.ndarray) -> str:
    return ", ".join(f"{t:.2f}" for t in times) + " s"


def strobe(run: Run) -> Figure:
    """The paper's Fig. 16: one stroboscopic picture of the final trial, seen from the side."""
    frames, times = run.strobe["frames"], run.strobe["times"]
    height, width = frames.shape[1:3]
    fig = figure(width / DPI * 1.25, height / DPI * 1.25 + 0.5)
    ax = fig.subplots()
    ax.imshow(composite(frames, run.strobe["background"]))
    ax.set_axis_off()
    ax.set_title(f"stroboscopic side view, {_label(run.trials['final'], run)}\n"
                 f"frames at t = {_times_text(times)} (fainter: earlier)", fontsize=9)
    return fig


def frames(run: Run) -> Figure:
    """The stroboscopic frames one by one, each with its time."""
    images, times = run.strobe["frames"], run.strobe["times"]
    ncols = min(4, len(images))
    nrows = math.ceil(len(images) / ncols)
    fig = figure(11, 11 / ncols * 0.75 * nrows + 0.5)
    for ax, image, t in zip(grid(fig, len(images), ncols), images, times, strict=True):
        ax.imshow(image)
        ax.set_axis_off()
        ax.set_title(f"t = {t:.2f} s", fontsize=9)
    fig.suptitle(f"frames of the {_label(run.trials['final'], run)}")
    return fig


@dataclass(frozen=True)
class FigureSpec:
    name: str  # file stem under figures/
    title: str
    needs: str  # a key of Run.missing ("states", "track", "strobe"), or "result": always
    draw: Callable[[Run], Figure]
    applies: Callable[[Run], bool] = lambda run: True  # else no figure, and no skip


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec("errors", "Error of each index per learning step", "result", errors),
    FigureSpec("coefficients", "Coefficients per learning step", "result", coefficients),
    FigureSpec("moves", "Moves learned one after another: trials and coefficients", "result",
               moves, applies=lambda run: bool(run.result.get("moves"))),
    FigureSpec("pace", "Pace and energy along the ladder", "result", pace,
               applies=lambda run: pace_totals(run.result.get("moves") or []) is not None),
    FigureSpec("skills", "The skill model: predicted and learned coefficients, trials against "
               "what was known", "result", skills,
               applies=lambda run: bool(predicted_moves(run))),
    FigureSpec("trajectory", "Free-hand trajectory, first and final trial", "track",
               trajectory),
    FigureSpec("strobe", "Stroboscopic view of the final trial", "strobe", strobe),
    FigureSpec("frames", "Frames of the final trial", "strobe", frames),
    FigureSpec("cog", "Centre of gravity: tracker estimate and true COM", "track", cog),
    FigureSpec("angles", "Desired and actual angles of the learned behaviours' joints",
               "states", angles),
    FigureSpec("torques", "Torques of the learned behaviours' joints and their limits",
               "states", torques),
)
