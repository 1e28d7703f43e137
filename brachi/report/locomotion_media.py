"""Video and stroboscopic picture of continuous locomotion (the paper's Figure 21), rendered
offscreen (the files keep the `brachi replay` command's names)."""

from __future__ import annotations

import numpy as np

from brachi.report.figures import composite
from brachi.report.render import RenderUnavailable, render_frames, side_camera
from brachi.run_folder import REPLAY_MP4, ReplayFolder

VIDEO_FPS = 10.0  # frames per second of the saved video (real time)
STROBE_FRAMES = 9


def write_media(out: ReplayFolder, model, frames: np.ndarray, times: np.ndarray,
                axes: list[tuple[float, float]]) -> tuple[list[str], str | None]:
    """replay.gif (always), replay.mp4 (when an encoder is installed), strobe.png and
    strobe_times.txt, written by `out`.

    Returns (files written, a note of what was skipped and why, or None). Raises nothing
    when rendering is unavailable: that is reported in the note.
    """
    (y0, _), (y1, _) = axes[0], axes[-1]  # the whole ladder (axes: its bars' (y, z), m)
    length, top = y1 - y0, max(z for _, z in axes)
    camera = side_camera((0.0, (y0 + y1) / 2, top - 0.55), 1.2 + 1.1 * length)
    try:
        images, background = render_frames(model, frames, camera, width=480, height=320)
    except RenderUnavailable as err:
        return [], f"video and strobe skipped: {err}"
    written = [out.write_gif(images, VIDEO_FPS)]
    note = None
    mp4 = out.write_mp4(images, VIDEO_FPS)
    if mp4 is not None:
        written.append(mp4)
    else:
        note = f"{REPLAY_MP4} skipped: no video encoder (pip install imageio-ffmpeg)"
    picks = np.linspace(0, len(images) - 1, min(STROBE_FRAMES, len(images))).round().astype(int)
    written.append(out.write_strobe(composite(images[picks], background),
                                    [times[i] for i in picks]))
    return written, note
