"""The output of `brachi replay`: replay.json, the video and the strobe picture."""

from __future__ import annotations

import importlib.util
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import imageio.v3 as iio

from brachi.runs.atomic import write_atomic, write_json
from brachi.runs.names import REPLAY_FILE, REPLAY_GIF, REPLAY_MP4, STROBE_PNG, STROBE_TIMES

__all__ = ["ReplayFolder", "image_bytes"]


def image_bytes(images: Any, extension: str, **options: Any) -> bytes:
    """An image, or a (N, H, W, 3) stack as an animation or video, encoded by imageio."""
    return iio.imwrite("<bytes>", images, extension=extension, **options)


class ReplayFolder:
    """The output of `brachi replay`: replay.json, and the video and strobe picture."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    @contextmanager
    def staged(self) -> Iterator[ReplayFolder]:
        """A ReplayFolder in a temporary folder whose files move into this one when the block
        ends without an error; with an error, nothing of it is left behind."""
        base = self.path.parent
        while not base.exists():
            base = base.parent
        tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=base))
        try:
            yield ReplayFolder(tmp)
            self.path.mkdir(parents=True, exist_ok=True)
            for file in tmp.iterdir():
                os.replace(file, self.path / file.name)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    def write_doc(self, doc: dict[str, Any]) -> Path:
        """`doc` as replay.json; its path."""
        self.path.mkdir(parents=True, exist_ok=True)
        write_json(self / REPLAY_FILE, doc)
        return self / REPLAY_FILE

    def write_gif(self, images: Any, fps: float) -> str:
        """replay.gif: `images` (N, H, W, 3) at `fps`, looping; its name."""
        write_atomic(self / REPLAY_GIF, image_bytes(images, ".gif", duration=1000 / fps,
                                                    loop=0))
        return REPLAY_GIF

    def write_mp4(self, images: Any, fps: float) -> str | None:
        """replay.mp4 (H.264) of `images` at `fps`; its name, or None without an encoder
        (imageio-ffmpeg)."""
        if importlib.util.find_spec("imageio_ffmpeg") is None:
            return None
        write_atomic(self / REPLAY_MP4, image_bytes(images, ".mp4", fps=fps, codec="libx264"))
        return REPLAY_MP4

    def write_strobe(self, image: Any, times: Sequence[float]) -> str:
        """strobe.png, and strobe_times.txt: the times (s) of its frames; the PNG's name."""
        write_atomic(self / STROBE_PNG, image_bytes(image, ".png"))
        write_atomic(self / STROBE_TIMES, " ".join(f"{t:.2f}" for t in times) + " s\n")
        return STROBE_PNG
