"""Robustness sweeps: many learn runs over axes of scenario overrides.

Every cell is one learn run with its own seed, computed by `run_cell` alone (a pure function
of the sweep file and the cell), so the local process pool and Ray give identical rows.
Finished cells are appended to sweep.jsonl as they come; `resume` skips them.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from brachi.config import load_scenario
from brachi.config.sweep import Cell, SweepSpec, cells
from brachi.learning import require_learners
from brachi.learning.session import learn
from brachi.runs import write_atomic
from brachi.runs.checks import read_sweep_rows

ROW_KEYS = ("cell", "overrides", "learner", "seed", "success", "steps", "trials",
            "bar_to_bar", "message", "wall_s")
TIMING_KEYS = ("wall_s",)


def run_cell(base: str, cell: Cell) -> dict:
    """One cell's learn run; the row sweep.csv and sweep.json keep."""
    scenario, tree = load_scenario(base, cell.set_values())
    result = learn(scenario, tree, None, learner=cell.learner)
    return {
        "cell": cell.id, "overrides": dict(cell.overrides), "learner": cell.learner,
        "seed": cell.seed, "success": result.success, "steps": result.steps,
        "trials": result.n_trials, "bar_to_bar": result.trials[-1].get("bar_to_bar")
        if result.trials else None, "message": result.message,
        "wall_s": round(result.wall_time, 3),
    }


def _local(base: str, todo: list[Cell], workers: int) -> Iterator[dict]:
    if workers <= 1:
        for cell in todo:
            yield run_cell(base, cell)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_cell, base, cell) for cell in todo]
        for future in as_completed(futures):
            yield future.result()


def _ray(base: str, todo: list[Cell], address: str | None) -> Iterator[dict]:
    try:
        import ray
    except ImportError:
        raise SweepError("the ray executor needs Ray: pip install 'brachi[ray]'") from None
    started = not ray.is_initialized()
    if started:
        ray.init(address=address, include_dashboard=False, log_to_driver=False,
                 **({} if address else {"num_cpus": os.cpu_count()}))
    try:
        task = ray.remote(run_cell)
        pending = [task.remote(base, cell) for cell in todo]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started:
            ray.shutdown()


class SweepError(RuntimeError):
    """A sweep cannot run as asked (a missing executor, a folder that is not a sweep's)."""


def run_sweep(spec: SweepSpec, base: Path, out: Path, executor: str = "local",
              address: str | None = None, resume: bool = False, workers: int | None = None,
              on_cell: Callable[[dict, int, int], None] | None = None) -> list[dict]:
    """Run every cell not yet in out/sweep.jsonl; write sweep.csv, sweep.json and the map."""
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out:1:1: '{out}' is a file: give a folder for the sweep")
    log_path = out / "sweep.jsonl"
    all_cells = cells(spec)
    done: dict[str, dict] = {}
    if log_path.exists():
        if not resume:
            raise SweepError(f"{log_path}:1:1: {out} holds a sweep already: add --resume, or "
                             "another --out")
        done = {row["cell"]: row for row in read_sweep_rows(log_path, [c.id for c in
                                                                      all_cells])}
    out.mkdir(parents=True, exist_ok=True)
    todo = [c for c in all_cells if c.id not in done]
    rows = dict(done)
    if log_path.exists() and not (raw := log_path.read_bytes()).endswith(b"\n") and raw:
        write_atomic(log_path, raw[: raw.rfind(b"\n") + 1])  # without the line a kill cut
    if todo:
        source = (_ray(str(base), todo, address) if executor == "ray"
                  else _local(str(base), todo, workers or os.cpu_count() or 1))
        with open(log_path, "a", encoding="utf-8") as log:
            for row in source:
                log.write(json.dumps(row) + "\n")
                log.flush()
                rows[row["cell"]] = row
                if on_cell is not None:
                    on_cell(row, len(rows), len(all_cells))
    ordered = [rows[c.id] for c in all_cells]
    write_tables(out, spec, ordered)
    return ordered


def sweep_job(spec: SweepSpec, base: Path, out: Path, executor: str = "local",
              address: str | None = None, resume: bool = False, workers: int | None = None,
              on_cell: Callable[[dict, int, int], None] | None = None) -> tuple[
                  list[dict], Path | None]:
    """`run_sweep`, then the success map: the rows, and OUT/success_map.png when drawn (two
    axes or more)."""
    require_learners(spec.learners)
    rows = run_sweep(spec, base, out, executor=executor, address=address, resume=resume,
                     workers=workers, on_cell=on_cell)
    figure = out / "success_map.png"
    return rows, figure if success_map(spec, rows, figure) else None


def write_tables(out: Path, spec: SweepSpec, rows: list[dict]) -> None:
    """sweep.csv (one row per cell, axes as columns) and sweep.json, written atomically."""
    axes = list(spec.axes)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["cell", *axes, *ROW_KEYS[2:]])
    for row in rows:
        writer.writerow([row["cell"], *(row["overrides"][a] for a in axes),
                         *(row[k] for k in ROW_KEYS[2:])])
    write_atomic(out / "sweep.csv", buffer.getvalue())
    doc = {"sweep": spec.name, "axes": spec.axis_values(), "learners": spec.learners,
           "seeds": spec.seeds, "cells": rows}
    write_atomic(out / "sweep.json", json.dumps(doc, indent=2) + "\n")


def learner_grid(rows: list[dict], learner: str, x: tuple[str, list], y: tuple[str, list]):
    """`learner`'s success rate and median trials to success over its rows, per cell of the
    (x axis, values) x (y axis, values) grid, as (len(y), len(x)) arrays (NaN: no row; no
    success)."""
    (xa, xs), (ya, ys) = x, y
    rate = np.full((len(ys), len(xs)), np.nan)
    med = np.full((len(ys), len(xs)), np.nan)
    for i, yv in enumerate(ys):
        for j, xv in enumerate(xs):
            sel = [r for r in rows if r["learner"] == learner
                   and r["overrides"][xa] == xv and r["overrides"][ya] == yv]
            if sel:
                rate[i, j] = np.mean([r["success"] for r in sel])
                ok = [r["trials"] for r in sel if r["success"]]
                med[i, j] = np.median(ok) if ok else np.nan
    return rate, med


def success_map(spec: SweepSpec, rows: Iterable[dict], path: Path) -> bool:
    """For the first two axes: success rate and median trials to success per cell (PNG), a
    row of the two for each learner. Returns False (and writes nothing) for a one-axis
    sweep."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes = spec.axis_values()
    if len(axes) < 2:
        return False
    (xa, xs), (ya, ys) = list(axes.items())[:2]
    rows = list(rows)
    fig, panels = plt.subplots(len(spec.learners), 2, figsize=(10, 4 * len(spec.learners)),
                               constrained_layout=True, squeeze=False)
    for learner, (a, b) in zip(spec.learners, panels, strict=True):
        rate, med = learner_grid(rows, learner, (xa, xs), (ya, ys))
        for ax, data, title, cmap in ((a, rate, "success rate", "RdYlGn"),
                                      (b, med, "median trials to success", "viridis_r")):
            im = ax.imshow(data, origin="lower", cmap=cmap, aspect="auto",
                           vmin=0 if ax is a else None, vmax=1 if ax is a else None)
            ax.set_xticks(range(len(xs)), [f"{x:g}" if isinstance(x, float) else x for x in xs])
            ax.set_yticks(range(len(ys)), [f"{y:g}" if isinstance(y, float) else y for y in ys])
            ax.set_xlabel(xa)
            ax.set_ylabel(ya)
            ax.set_title(f"{learner}: {title}")
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if np.isfinite(data[i, j]):
                        ax.text(j, i, f"{data[i, j]:.2g}", ha="center", va="center",
                                fontsize=9)
            fig.colorbar(im, ax=ax)
    fig.suptitle(f"{spec.name}: {len(rows)} learn runs ({', '.join(spec.learners)})")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
