"""Video and stroboscopic picture of continuous locomotion (the paper's Figure 21), rendered
offscreen (the files keep the `brachi replay` command's names)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from brachi.report.figures import composite
from brachi.report.render import RenderUnavailable, render_frames, side_camera

VIDEO_FPS = 10.0  # frames per second of the saved video (real time)
STROBE_FRAMES = 9


def write_media(out: Path, model, frames: np.ndarray, times: np.ndarray,
                ladder_length: float, height: float) -> tuple[list[str], str | None]:
    """replay.gif (always), replay.mp4 (when an encoder is installed), strobe.png.

    Returns (files written, a note of what was skipped and why, or None). Raises nothing
    when rendering is unavailable: that is reported in the note.
    """
    import imageio.v3 as iio

    camera = side_camera((0.0, ladder_length / 2, height - 0.55), 1.2 + 1.1 * ladder_length)
    try:
        images, background = render_frames(model, frames, camera, width=480, height=320)
    except RenderUnavailable as err:
        return [], f"video and strobe skipped: {err}"
    written = []
    iio.imwrite(out / "replay.gif", images, duration=1000 / VIDEO_FPS, loop=0)
    written.append("replay.gif")
    note = None
    if importlib.util.find_spec("imageio_ffmpeg") is not None:
        iio.imwrite(out / "replay.mp4", images, fps=VIDEO_FPS, codec="libx264")
        written.append("replay.mp4")
    else:
        note = "replay.mp4 skipped: no video encoder (pip install imageio-ffmpeg)"
    picks = np.linspace(0, len(images) - 1, min(STROBE_FRAMES, len(images))).round().astype(int)
    iio.imwrite(out / "strobe.png", composite(images[picks], background))
    written.append("strobe.png")
    (out / "strobe_times.txt").write_text(
        " ".join(f"{times[i]:.2f}" for i in picks) + " s\n", encoding="utf-8")
    return written, note
