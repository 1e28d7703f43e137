"""`brachi sweep`: robustness sweeps on this machine's cores or on a Ray cluster."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

from brachi.cli.console import config_errors, fail, interruptible, stderr, stdout
from brachi.config.sweep import cells, load_sweep

EXAMPLE = "brachi sweep scenarios/sweeps/overhand-robustness.yaml --executor ray"


class Executor(StrEnum):
    local = "local"
    ray = "ray"


def sweep(
    sweep_file: Annotated[Path, typer.Argument(metavar="SWEEP.yaml", show_default=False,
                                               help="Sweep file: base scenario, axes, "
                                               "learners, seeds.")],
    out: Annotated[Path | None, typer.Option("--out", "-o", show_default=False,
                                             help="Output folder; default runs/sweep-NAME.")]
    = None,
    executor: Annotated[Executor, typer.Option(help="local: a process pool over the cores; "
                                               "ray: Ray tasks.")] = Executor.local,
    address: Annotated[str | None, typer.Option(help="Ray cluster address; default: start a "
                                                "local Ray.", show_default=False)] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Skip the cells already in "
                                         "OUT/sweep.jsonl.")] = False,
    workers: Annotated[int | None, typer.Option(min=1, help="Local processes; default the "
                                                "cores.", show_default=False)] = None,
) -> None:
    """Run every cell (axis values x learner x seed) as one learn run.

    Writes sweep.jsonl (a line per finished cell), sweep.csv and sweep.json (a row per cell:
    overrides, learner, seed, success, steps, trials, wall time) and, for two or more axes,
    success_map.png. Exits 0 when every cell ran.
    """
    from brachi.studies.sweep import SweepError, sweep_job

    with config_errors():
        spec, base = load_sweep(sweep_file)
    out = out or Path("runs") / f"sweep-{spec.name}"
    progress = Progress("[progress.description]{task.description}", BarColumn(),
                        MofNCompleteColumn(), TimeElapsedColumn(),
                        console=stderr(piped_wrap=False))
    task = progress.add_task(f"{spec.name} ({executor.value})", total=len(cells(spec)))

    def on_cell(row: dict, done: int, total: int) -> None:
        mark = "ok" if row["success"] else "--"
        progress.console.print(f"{mark} {row['cell']}: {row['trials']} trials", markup=False)
        progress.update(task, completed=done)

    resume_command = f"brachi sweep {sweep_file} --out {out} --resume"
    try:
        with progress, config_errors(), interruptible(lambda: resume_command):
            rows, figure = sweep_job(spec, base, out, executor=executor.value, address=address,
                                     resume=resume, workers=workers, on_cell=on_cell)
    except SweepError as err:
        fail(str(err))
    counts = [f"{sum(r['success'] for r in rows if r['learner'] == name)} of "
              f"{sum(r['learner'] == name for r in rows)} cells learned"
              + (f" by {name}" if len(spec.learners) > 1 else "") for name in spec.learners]
    stdout().print(f"{', '.join(counts)}; {out / 'sweep.csv'}"
                   + (f", {figure}" if figure else ""), soft_wrap=True)
