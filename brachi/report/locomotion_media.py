"""Video and stroboscopic picture of continuous locomotion (the paper's Figure 21), rendered
offscreen (the files keep the `brachi replay` command's names)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from brachi.report.figures import composite
from brachi.report.render import RenderUnavailable, render_frames, side_camera
from brachi.runs import ReplayFolder
from brachi.runs.names import REPLAY_MP4

VIDEO_FPS = 10.0  # frames per second of the saved video (real time)
STROBE_FRAMES = 9


FOLLOW = 2.0  # m of ladder in the video's view; a longer ladder is followed, not fitted


def write_media(out: ReplayFolder, model, frames: np.ndarray, times: np.ndarray,
                axes: list[tuple[float, float]]) -> tuple[list[str], str | None]:
    """replay.gif (always), replay.mp4 (when an encoder is installed), strobe.png and
    strobe_times.txt, written by `out`. axes: the ladder's bars' (y, z), m.

    The video shows the whole ladder when it is at most FOLLOW long, else a camera that
    follows the robot along it; the strobe always shows the whole ladder. Returns (files
    written, a note of what was skipped and why, or None). Raises nothing when rendering is
    unavailable: that is reported in the note.
    """
    (y0, _), (y1, _) = axes[0], axes[-1]
    length, top = y1 - y0, max(z for _, z in axes)
    whole = side_camera((0.0, (y0 + y1) / 2, top - 0.55), 1.2 + 1.1 * length)
    try:
        if length <= FOLLOW:
            images, background = render_frames(model, frames, whole, width=480, height=320)
            strobe_images, strobe_background = images, background
        else:
            images, _ = render_frames(model, frames, _following(model, frames, axes),
                                      width=480, height=320)
            width, height = 1280, 320  # the whole ladder in a wide picture
            fovy = math.radians(float(model.vis.global_.fovy))
            wide = side_camera((0.0, (y0 + y1) / 2, top - 0.55),
                               (length + 1.5) / (2 * math.tan(fovy / 2) * width / height))
            strobe_images, strobe_background = render_frames(model, frames, wide, width,
                                                             height)
    except RenderUnavailable as err:
        return [], f"video and strobe skipped: {err}"
    written = [out.write_gif(images, VIDEO_FPS)]
    note = None
    mp4 = out.write_mp4(images, VIDEO_FPS)
    if mp4 is not None:
        written.append(mp4)
    else:
        note = f"{REPLAY_MP4} skipped: no video encoder (pip install imageio-ffmpeg)"
    picks = np.linspace(0, len(strobe_images) - 1,
                        min(STROBE_FRAMES, len(strobe_images))).round().astype(int)
    written.append(out.write_strobe(composite(strobe_images[picks], strobe_background),
                                    [times[i] for i in picks]))
    return written, note


def _following(model, frames: np.ndarray, axes: list[tuple[float, float]]) -> list:
    """A side camera per frame, its look-at point at the robot's y (smoothed over about a
    second, so the view glides), the ladder's height."""
    root = model.jnt_qposadr[int(np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)[0])]
    y = frames[:, root + 1]
    k = max(1, int(VIDEO_FPS))
    smooth = np.convolve(np.pad(y, k, mode="edge"), np.ones(2 * k + 1) / (2 * k + 1), "valid")
    top = max(z for _, z in axes)
    return [side_camera((0.0, float(v), top - 0.55), 1.2 + 1.1 * FOLLOW) for v in smooth]
