"""The report's figures as PNG, drawn side by side in forked processes when cores allow.

matplotlib draws in Python, under one interpreter lock, and the report's figures take
0.2-1.5 s each: on more than one core they are drawn at once, one process per core, and a
learn job draws the learning's figures while it re-runs and renders the trials. A figure's
bytes depend on its data alone, not on the process that drew it.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from pathlib import Path

from brachi.report import figures
from brachi.report.figures import FigureSpec
from brachi.report.plotting import png_bytes
from brachi.report.run import Run, read_run

__all__ = ["draw_pngs", "learning_figures_meanwhile"]

_work: tuple[Run, Sequence[FigureSpec]] | None = None  # a worker's, inherited at the fork


def draw_pngs(run: Run, specs: Sequence[FigureSpec], workers: int | None = None) -> list[bytes]:
    """Each figure of `specs` as PNG, in their order. workers: processes drawing at once
    (default: the cores; 1 draws them here, one after another)."""
    workers = min(_workers(workers), len(specs))
    if workers < 2:
        return [png_bytes(spec.draw(run)) for spec in specs]
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                             initializer=_adopt, initargs=(run, specs)) as pool:
        return list(pool.map(_draw, range(len(specs))))


@contextmanager
def learning_figures_meanwhile(folder: Path, workers: int | None = None
                               ) -> Iterator[Callable[[], dict[str, bytes]]]:
    """Draw the figures of result.json alone (the learning's) in a forked process while the
    block runs (and writes states/); yields a function that waits for them: name -> PNG.
    With one worker, nothing is drawn meanwhile (the function gives {})."""
    if _workers(workers) < 2:
        yield dict
        return
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        yield pool.submit(_learning_figures, folder).result


def _workers(workers: int | None) -> int:
    # fork: a worker starts at once with the run and matplotlib already loaded (a spawned
    # one would import them again); macOS and Windows draw in the process instead. The
    # default counts the cores this process may run on: two workers on one core are slower
    if not sys.platform.startswith("linux"):
        return 1
    return workers or len(os.sched_getaffinity(0))


def _learning_figures(folder: Path) -> dict[str, bytes]:
    run = read_run(folder, states=False)
    return {spec.name: png_bytes(spec.draw(run)) for spec in figures.FIGURES
            if spec.needs == "result" and spec.applies(run)}


def _adopt(run: Run, specs: Sequence[FigureSpec]) -> None:
    global _work
    _work = run, specs


def _draw(i: int) -> bytes:
    run, specs = _work
    return png_bytes(specs[i].draw(run))
