"""Offscreen frames of a trial with MuJoCo's renderer (EGL or OSMesa on a CPU machine).

Used at learn time only: the report later reads the saved frames. The GL backend is chosen
by ``MUJOCO_GL`` when MuJoCo is first imported (brachi picks ``egl`` on a machine without a
display); ``MUJOCO_GL=disable`` or a missing GL library raises `RenderUnavailable`, whose
message says what to install.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import mujoco
import numpy as np

GL_HINT = ("to render, install a GL library and select it: `apt-get install libegl1` with "
           "MUJOCO_GL=egl, or `apt-get install libosmesa6` with MUJOCO_GL=osmesa; then run "
           "`brachi learn` again")
WIDTH, HEIGHT = 640, 480  # pixels of one frame
AWAY = 50.0  # m the robot is moved along x to render the empty scene


class RenderUnavailable(RuntimeError):
    """No offscreen GL context could be made; the message names the cause and the fix."""


def side_camera(lookat: Sequence[float], distance: float) -> mujoco.MjvCamera:
    """A free camera on the +x side looking along -x at `lookat` (m): the yz plane, as the
    paper's stroboscopic photographs show the robot from the side."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = lookat
    cam.distance = distance
    cam.azimuth = 180.0
    cam.elevation = -4.0
    return cam


def render_frames(model: mujoco.MjModel, qpos: np.ndarray,
                  camera: mujoco.MjvCamera | Sequence[mujoco.MjvCamera],
                  width: int = WIDTH, height: int = HEIGHT) -> tuple[np.ndarray, np.ndarray]:
    """RGB frames of the states `qpos` (F, nq), and one of the scene without the robot (seen
    by the first camera). `camera`: one for every frame, or one per frame.

    Returns (frames (F, height, width, 3) uint8, background (height, width, 3) uint8).
    Raises RenderUnavailable when no GL context can be made.
    """
    backend = os.environ.get("MUJOCO_GL", "")
    if backend.lower() == "disable":
        raise RenderUnavailable(f"rendering is disabled (MUJOCO_GL=disable); {GL_HINT}")
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as err:  # the GL libraries raise many kinds; all mean "no context"
        raise RenderUnavailable(f"no offscreen GL context (MUJOCO_GL={backend or 'unset'}: "
                                f"{type(err).__name__}: {err}); {GL_HINT}") from err
    data = mujoco.MjData(model)
    try:
        cameras = [camera] * len(qpos) if isinstance(camera, mujoco.MjvCamera) else camera
        frames = np.empty((len(qpos), height, width, 3), np.uint8)
        for i, q in enumerate(qpos):
            frames[i] = _render(renderer, model, data, q, cameras[i])
        empty = np.array(qpos[0], float)
        free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
        if free.size:
            empty[model.jnt_qposadr[free[0]]] += AWAY
        background = _render(renderer, model, data, empty, cameras[0] if len(cameras) else
                             camera)
    finally:
        renderer.close()
    return frames, background


def _render(renderer: mujoco.Renderer, model: mujoco.MjModel, data: mujoco.MjData,
            qpos: np.ndarray, camera: mujoco.MjvCamera) -> np.ndarray:
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    renderer.update_scene(data, camera=camera)
    return renderer.render().copy()

