"""The envelope study (`brachi envelope`): the first move over a grid of (gap, rise) and
random ladders learned in place, every move, then crossed by a replay.

OUT holds study.json (what was asked), envelope.jsonl (a line per finished grid cell or
ladder, as they come; `resume` skips them), grid/ (each cell's two-bar ladder file),
ladders/ (each random ladder's file, its learn run folder and that folder's replay/),
and at the end envelope.json (every row and the summaries) and envelope.png
(`brachi.studies.envelope.envelope_map`). Cells run in a process pool, the ladders first
(they are the longest); a cell's row does not depend on the pool.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from brachi.config.errors import ConfigError
from brachi.jobs.errors import JobError
from brachi.jobs.learn import LearnJob, learn_job
from brachi.jobs.replay import replay_job
from brachi.runs import RunFolder, RunFolderError, write_atomic
from brachi.studies.envelope import (
    EnvelopeSpec,
    envelope_map,
    grid_cells,
    grid_summary,
    ladder_row,
    ladders_summary,
    run_grid_cell,
)

__all__ = ["EnvelopeResult", "envelope_job", "run_ladder_cell"]

LOG, STUDY, DOC, FIGURE = "envelope.jsonl", "study.json", "envelope.json", "envelope.png"


@dataclass
class EnvelopeResult:
    """What the study found: its folder, the grid's and the ladders' rows, envelope.json's
    document."""

    out: Path
    grid: list[dict]
    ladders: list[dict]
    doc: dict


def run_ladder_cell(spec: EnvelopeSpec, index: int, out: Path) -> dict:
    """Random ladder `index`: its file, learned in place (a run folder cut short is resumed),
    replayed from rest with what was learned; its row (`ladder_row`). A ladder whose learn
    or replay stops on an error (a file refused, say) is a row with that `error`, not learned
    and not crossed, so the study goes on; `--resume` runs it again."""
    seed, ladder = spec.ladder(index)
    folder = out / "ladders"
    folder.mkdir(parents=True, exist_ok=True)
    file, run_dir = folder / f"seed-{seed}.yaml", folder / f"seed-{seed}"
    if not file.is_file():
        write_atomic(file, spec.ladder_text(index))
    run, result = str(run_dir.relative_to(out)), None
    try:
        _learn_ladder(spec, seed, file, run_dir)
        result = RunFolder(run_dir).read_result()
        replay = replay_job(run_dir, video=False).doc
    except (ConfigError, RunFolderError) as err:
        return {**ladder_row(seed, ladder, result, None), "run": run, "error": str(err)}
    return {**ladder_row(seed, ladder, result, replay), "run": run}


def _learn_ladder(spec: EnvelopeSpec, seed: int, file: Path, run_dir: Path) -> None:
    if (run_dir / "config.json").is_file():
        try:
            learn_job(LearnJob(resume=run_dir, report=False, workers=1))
        except JobError as err:
            if "nothing to resume" not in str(err):
                raise
    else:
        overrides = [*spec.overrides, f"seed={seed}",
                     *([f"tracker.noise={spec.noise:g}"] if spec.noise is not None else []),
                     *([f"learning.learner={spec.learner}"] if spec.learner else [])]
        learn_job(LearnJob(spec.scenario, overrides=overrides, out=run_dir, ladder=file,
                           report=False, workers=1))


def _grid_task(spec: EnvelopeSpec, cell, out: Path) -> dict:
    folder = out / "grid"
    folder.mkdir(parents=True, exist_ok=True)
    return {"kind": "grid", **run_grid_cell(spec, cell, folder)}


def _ladder_task(spec: EnvelopeSpec, index: int, out: Path) -> dict:
    return {"kind": "ladder", **run_ladder_cell(spec, index, out)}


def _key(row: dict) -> str:
    return f"grid:{row['cell']}" if row["kind"] == "grid" else f"ladder:{row['ladder']}"


def _tasks(spec: EnvelopeSpec) -> list[tuple[str, Callable, object]]:
    ladders = [(f"ladder:{spec.ladder(i)[0]}", _ladder_task, i) for i in range(spec.ladders)]
    return [*ladders, *((f"grid:{c.id}", _grid_task, c) for c in grid_cells(spec))]


def _run(spec: EnvelopeSpec, todo: list, out: Path, workers: int) -> Iterator[dict]:
    if workers <= 1:
        for _, task, arg in todo:
            yield task(spec, arg, out)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(task, spec, arg, out) for _, task, arg in todo]
        for future in as_completed(futures):
            yield future.result()


def _study_doc(spec: EnvelopeSpec) -> dict:
    return json.loads(json.dumps(dataclasses.asdict(spec)))


def _read_done(out: Path, keys: set[str]) -> dict[str, dict]:
    log = out / LOG
    done: dict[str, dict] = {}
    raw = log.read_bytes()
    whole = raw[: raw.rfind(b"\n") + 1]  # without a line a kill cut short
    if whole != raw:
        write_atomic(log, whole)
    for line_no, line in enumerate(whole.decode("utf-8").splitlines(), start=1):
        try:
            row = json.loads(line)
            key = _key(row)
        except (ValueError, KeyError, TypeError):
            raise JobError(f"{log}:{line_no}:1: not a row of this study") from None
        if key not in keys:
            raise JobError(f"{log}:{line_no}:1: {key} is not a cell of this study")
        if "error" in row:  # stopped on an error: run again
            done.pop(key, None)
            continue
        done[key] = row
    return done


def envelope_job(spec: EnvelopeSpec, out: Path, workers: int | None = None,
                 resume: bool = False,
                 on_row: Callable[[dict, int, int], None] | None = None) -> EnvelopeResult:
    """Run every grid cell and random ladder not yet in OUT/envelope.jsonl (see the module's
    doc); write envelope.json and envelope.png. `on_row(row, done, total)` after each."""
    if out.exists() and not out.is_dir():
        raise JobError(f"--out:1:1: '{out}' is a file: give a folder for the study")
    tasks = _tasks(spec)
    if not tasks:
        raise JobError("--ladders:1:1: nothing to run: give --ladders N, or a grid")
    study, done = _study_doc(spec), {}
    if (out / STUDY).is_file():
        if not resume:
            raise JobError(f"{out / STUDY}:1:1: {out} holds a study already: add --resume, "
                           "or another --out")
        if json.loads((out / STUDY).read_text(encoding="utf-8")) != study:
            raise JobError(f"{out / STUDY}:1:1: the study in {out} was asked with other "
                           "settings: resume it with the same ones, or give another --out")
        if (out / LOG).is_file():
            done = _read_done(out, {k for k, _, _ in tasks})
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / STUDY, json.dumps(study, indent=2) + "\n")
    todo = [t for t in tasks if t[0] not in done]
    with open(out / LOG, "a", encoding="utf-8") as log:
        for row in _run(spec, todo, out, workers or os.cpu_count() or 1):
            log.write(json.dumps(row) + "\n")
            log.flush()
            done[_key(row)] = row
            if on_row is not None:
                on_row(row, len(done), len(tasks))
    rows = [done[k] for k, _, _ in tasks]
    grid = [r for r in rows if r["kind"] == "grid"]
    ladders = [r for r in rows if r["kind"] == "ladder"]
    doc = {"study": study, "grid": {"summary": grid_summary(grid), "cells": grid},
           "ladders": {"summary": ladders_summary(ladders), "ladders": ladders}}
    write_atomic(out / DOC, json.dumps(doc, indent=2) + "\n")
    envelope_map(spec, grid, ladders, out / FIGURE)
    return EnvelopeResult(out, grid, ladders, doc)
