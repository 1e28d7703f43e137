"""A trial played back in MuJoCo's viewer (``brachi view``).

The trial is run first, by the same engine as ``brachi trial`` (``TrialRunner``), with the
state recorded before every physics step; the viewer then plays that state back in real time
(``--speed``), so what it shows is exactly the trial that was measured. Space pauses and
resumes, Backspace starts again. Needs a display: without one it says so and exits 1.
"""

from __future__ import annotations

import os
import re
import sys
import threading
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

__all__ = ["Keys", "Recording", "display_problem", "glfw_problem", "launch", "open_viewer",
           "play", "record", "side_view", "viewer_problem"]

NO_DISPLAY_HINT = ("to look at a trial without a display, render it to files instead: "
                   "`brachi replay RUN_DIR --video` (replay.gif, strobe.png), the report of "
                   "`brachi learn` (report.html), or `brachi trial SCENARIO` for its numbers")
KEY_SPACE, KEY_BACKSPACE = 32, 259  # GLFW key codes
LAUNCH_TIMEOUT = 30.0  # s to wait for the viewer's window


@dataclass(frozen=True)
class Recording:
    """A trial's state before each physics step: times (T,) s, qpos (T, nq), and the grips'
    equality constraints switched on or off, eq_active (T, neq)."""

    times: Any
    qpos: Any
    eq_active: Any


def display_problem(env: dict[str, str] | None = None, platform: str | None = None) -> str | None:
    """Why no viewer window can open here, or None when one may: on Linux (and other X11 or
    Wayland systems) neither DISPLAY nor WAYLAND_DISPLAY is set."""
    env = os.environ if env is None else env
    platform = sys.platform if platform is None else platform
    if platform in ("darwin", "win32"):
        return None
    if not env.get("DISPLAY") and not env.get("WAYLAND_DISPLAY"):
        return "no display: neither DISPLAY nor WAYLAND_DISPLAY is set"
    return None


def glfw_problem() -> str | None:
    """Why GLFW (the viewer's windowing library) cannot start here, or None. Probed first
    because the viewer starts GLFW in a thread of its own, where a failure would leave the
    caller waiting; the probe shuts GLFW down again, so the viewer starts it as it would."""
    if sys.platform == "darwin":  # GLFW belongs to mjpython's main thread there
        return None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            import glfw

            ok = glfw.init()
        except Exception as err:  # pyglfw raises its own types, or ImportError
            return f"could not start GLFW: {err}"
        if ok:
            glfw.terminate()
            return None
    said = "; ".join(re.sub(r"^\(\d+\) b'(.*)'$", r"\1", str(w.message)) for w in caught)
    return "could not start GLFW" + (f" ({said})" if said else "")


def record(runner: Any, values: dict[str, float] | None, seed: int) -> tuple[Any, Recording]:
    """Run one trial on ``runner`` (a TrialRunner) and keep its state before each physics
    step, read through MuJoCo's control callback (which observes and changes nothing)."""
    states: dict[float, tuple[Any, Any]] = {}

    def observe(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        states[round(float(data.time), 9)] = (data.qpos.copy(), data.eq_active.copy())

    previous = mujoco.get_mjcb_control()  # process-wide: put back whatever was there
    mujoco.set_mjcb_control(observe)
    try:
        result = runner.run(values, seed=seed)
    finally:
        mujoco.set_mjcb_control(previous)
    times = np.array(sorted(states))
    return result, Recording(times, np.array([states[t][0] for t in times]),
                             np.array([states[t][1] for t in times]))


class Keys:
    """Space pauses and resumes, Backspace restarts (called from the viewer's thread)."""

    def __init__(self) -> None:
        self.paused = False
        self.restart = False

    def __call__(self, key: int) -> None:
        if key == KEY_SPACE:
            self.paused = not self.paused
        elif key == KEY_BACKSPACE:
            self.restart = True


def play(handle: Any, model: Any, data: Any, rec: Recording, speed: float = 1.0,
         loop: bool = False, keys: Keys | None = None,
         clock: Callable[[], float] = time.monotonic,
         sleep: Callable[[float], None] = time.sleep) -> int:
    """Show ``rec`` in the viewer ``handle`` at ``speed`` times real time until the window
    closes; at the end, start again if ``loop``, else hold the last frame. Returns the number
    of frames shown (viewer syncs)."""
    keys = keys or Keys()
    start, paused_at, shown, last = clock(), None, 0, (-1, False)
    while handle.is_running():
        now = clock()
        if keys.restart:
            keys.restart, start, paused_at = False, now, None
        if keys.paused and paused_at is None:
            paused_at = now
        elif not keys.paused and paused_at is not None:
            start, paused_at = start + (now - paused_at), None
        t = ((now if paused_at is None else paused_at) - start) * speed
        if loop and t > rec.times[-1]:
            start, t = now, 0.0
        i = min(int(np.searchsorted(rec.times, t, side="right")) - 1, len(rec.times) - 1)
        i = max(i, 0)
        if (i, keys.paused) != last:
            with handle.lock():
                data.qpos[:] = rec.qpos[i]
                data.eq_active[:] = rec.eq_active[i]
                data.time = rec.times[i]
                mujoco.mj_forward(model, data)
            last = (i, keys.paused)
            if hasattr(handle, "set_texts"):  # mujoco >= 3.3: the trial's clock in a corner
                handle.set_texts((None, mujoco.mjtGridPos.mjGRID_TOPLEFT, "trial time",
                                  f"{rec.times[i]:.2f} s" + (" (paused)" if keys.paused else "")))
        handle.sync()
        shown += 1
        sleep(1 / 60)
    return shown


def launch(model: Any, data: Any, keys: Keys) -> Any:
    """The passive viewer's handle; raises RuntimeError when it cannot open (an error in the
    viewer's own thread included: caught by a temporary threading.excepthook)."""
    import mujoco.viewer

    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["handle"] = mujoco.viewer.launch_passive(model, data, key_callback=keys)
        except Exception as err:  # reported below, whatever it is
            box["error"] = err

    if sys.platform == "darwin":  # must run on this thread, under mjpython
        target()
    else:
        previous = threading.excepthook
        threading.excepthook = lambda args: box.setdefault("error", args.exc_value)
        try:
            threading.Thread(target=target, daemon=True).start()
            deadline = time.monotonic() + LAUNCH_TIMEOUT
            while not box and time.monotonic() < deadline:
                time.sleep(0.05)
        finally:
            threading.excepthook = previous
    if "handle" in box:
        return box["handle"]
    if "error" in box:
        raise RuntimeError(str(box["error"]) or type(box["error"]).__name__)
    raise RuntimeError(f"the viewer's window did not open within {LAUNCH_TIMEOUT:g} s")


def side_view(handle: Any, scenario: Any) -> None:
    """Start the camera on the +x side looking along -x at the swing between the start and the
    target bar, as the report's pictures show it (drag to move it)."""
    ladder = scenario.ladder
    with handle.lock():
        cam = handle.cam
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        (y0, z0), (y1, z1) = ladder.axes[ladder.start], ladder.axes[ladder.target]
        cam.lookat[:] = (0.0, 0.5 * (y0 + y1), 0.5 * (z0 + z1) - 0.6)
        cam.distance = 2.2 + 1.5 * abs(y1 - y0)
        cam.azimuth, cam.elevation = 180.0, -8.0


def viewer_problem() -> str | None:
    """Why no viewer can open here (no display, or GLFW will not start), or None."""
    return display_problem() or glfw_problem()


def open_viewer(model: Any, data: Any, keys: Keys) -> Any:
    """`launch`, with a RuntimeError that says what to do on macOS."""
    try:
        return launch(model, data, keys)
    except RuntimeError as err:
        hint = (" (on macOS run it under mjpython: `mjpython -m brachi view ...`)"
                if sys.platform == "darwin" else "")
        raise RuntimeError(f"{err}{hint}") from None
