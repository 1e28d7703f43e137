"""The report's figures as PNG, drawn side by side in forked processes when cores allow.

matplotlib draws in Python, under one interpreter lock, and the report's figures take
0.2-1.5 s each: on more than one core they are drawn at once, one process per core. A
figure's bytes depend on its data alone, not on the process that drew it.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

from brachi.report import figures
from brachi.report.figures import FigureSpec
from brachi.report.run import Run

__all__ = ["draw_pngs"]

_work: tuple[Run, Sequence[FigureSpec]] | None = None  # a worker's, inherited at the fork


def draw_pngs(run: Run, specs: Sequence[FigureSpec], workers: int | None = None) -> list[bytes]:
    """Each figure of `specs` as PNG, in their order. workers: processes drawing at once
    (default: the cores; 1 draws them here, one after another)."""
    workers = min(workers or os.cpu_count() or 1, len(specs))
    # fork: the workers start at once with the run and matplotlib already loaded (a spawned
    # worker would import them again); macOS and Windows draw here instead
    if workers < 2 or not sys.platform.startswith("linux"):
        return [figures.png_bytes(spec.draw(run)) for spec in specs]
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                             initializer=_adopt, initargs=(run, specs)) as pool:
        return list(pool.map(_draw, range(len(specs))))


def _adopt(run: Run, specs: Sequence[FigureSpec]) -> None:
    global _work
    _work = run, specs


def _draw(i: int) -> bytes:
    run, specs = _work
    return figures.png_bytes(specs[i].draw(run))
