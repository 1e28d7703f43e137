"""`brachi envelope`: the first move over a grid of gaps and rises, and random ladders
learned in place (`brachi.jobs.envelope`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

from brachi.cli.console import (
    ScenarioArg,
    SetOption,
    config_errors,
    interruptible,
    span,
    stderr,
    stdout,
)
from brachi.studies.envelope import GRID_GAPS, GRID_RISES

EXAMPLE = "brachi envelope overhand --out runs/envelope-overhand"


def _values(text: str, option: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise typer.BadParameter(f"comma-separated numbers (m), got {text!r}",
                                 param_hint=option) from None
    return values


GAPS = ",".join(f"{g:.2f}" for g in GRID_GAPS)
RISES = ",".join(f"{r:+.2f}" for r in GRID_RISES)
OutOption = Annotated[Path | None, typer.Option(
    "--out", "-o", show_default=False, help="Output folder; default runs/envelope-NAME.")]
GapsOption = Annotated[str, typer.Option(help="The grid's gaps, m, comma-separated.")]
RisesOption = Annotated[str, typer.Option(help="The grid's rises, m, comma-separated.")]
SeedsOption = Annotated[int, typer.Option(min=1, max=100, help="Learn runs a grid cell, each "
                                          "with its own seed.")]
NoiseOption = Annotated[float | None, typer.Option(
    min=0, max=0.05, help="Tracker noise, m (default the scenario's).", show_default=False)]
NoGridOption = Annotated[bool, typer.Option("--no-grid", help="Random ladders only.")]
LaddersOption = Annotated[int, typer.Option(min=0, max=1000, help="Random ladders learned in "
                                            "place, every move, and replayed.")]
BarsOption = Annotated[int, typer.Option(min=2, max=64, help="Bars of a random ladder.")]
LadderGapsOption = Annotated[str, typer.Option(metavar="LOW:HIGH",
                                               help="m: a random ladder's gaps.")]
RiseOption = Annotated[float, typer.Option(help="m: a random ladder's rises within +-RISE.")]
BandOption = Annotated[float, typer.Option(help="m: every bar within +-BAND of bar 0.")]
FirstSeedOption = Annotated[int, typer.Option(
    min=0, help="First seed: of the grid's runs and of the random ladders (seeds SEED .. "
    "SEED + LADDERS - 1).")]
LearnerOption = Annotated[str | None, typer.Option(help="Learner (default the scenario's).",
                                                   show_default=False)]
WorkersOption = Annotated[int | None, typer.Option(min=1, help="Processes; default the cores.",
                                                   show_default=False)]
ResumeOption = Annotated[bool, typer.Option("--resume", help="Skip what OUT/envelope.jsonl "
                                            "holds (the same settings).")]


def envelope(
    scenario: ScenarioArg,
    out: OutOption = None,
    gaps: GapsOption = GAPS,
    rises: RisesOption = RISES,
    seeds: SeedsOption = 1,
    noise: NoiseOption = None,
    no_grid: NoGridOption = False,
    ladders: LaddersOption = 0,
    bars: BarsOption = 12,
    ladder_gaps: LadderGapsOption = "0.30:0.50",
    rise: RiseOption = 0.08,
    band: BandOption = 0.08,
    seed: FirstSeedOption = 0,
    learner: LearnerOption = None,
    set_: SetOption = None,
    workers: WorkersOption = None,
    resume: ResumeOption = False,
) -> None:
    """Learn the first move over a grid of (gap, rise) from rest, and random ladders in
    place (every move, then a replay from rest): where in the envelope the scenario learns.

    Writes envelope.jsonl (a line per cell or ladder), envelope.json (every row: learned or
    not, trials, rails; and the summaries) and envelope.png. Exits 0 when every cell and
    ladder learned, 1 otherwise.
    """
    from brachi.jobs.envelope import envelope_job
    from brachi.studies.envelope import EnvelopeSpec

    base = _scenario(scenario, set_, learner)
    spec = EnvelopeSpec(
        scenario=str(scenario), overrides=tuple(set_ or ()),
        gaps=() if no_grid else _values(gaps, "--gaps"),
        rises=() if no_grid else _values(rises, "--rises"), seeds=seeds, noise=noise,
        ladders=ladders, bars=bars, ladder_gaps=span(ladder_gaps, "--ladder-gaps"), rise=rise,
        band=band, seed=seed, learner=learner)
    _check_ladders(spec)
    out = out or Path("runs") / f"envelope-{base.name}"
    progress = Progress("[progress.description]{task.description}", BarColumn(),
                        MofNCompleteColumn(), TimeElapsedColumn(),
                        console=stderr(piped_wrap=False))
    task = progress.add_task(f"envelope of {base.name}", total=None)

    def on_row(row: dict, done: int, total: int) -> None:
        progress.update(task, completed=done, total=total)
        progress.console.print(_row_line(row), markup=False)

    resume_command = f"brachi envelope {scenario} --out {out} --resume (and the same options)"
    with config_errors(), interruptible(lambda: resume_command), progress:
        done = envelope_job(spec, out, workers=workers, resume=resume, on_row=on_row)
    _summary(done)
    every = all(r["success"] for r in done.grid) and all(r["learned"] and r["crossed"]
                                                          for r in done.ladders)
    raise typer.Exit(0 if every else 1)


def _scenario(scenario: Path, set_: list[str] | None, learner: str | None):
    """The scenario as given, its learner (or `learner`) one that is installed."""
    from brachi.config import load_scenario
    from brachi.learning import require_learners

    with config_errors():
        base, _ = load_scenario(scenario, list(set_ or ()))
        require_learners([learner or base.learning.learner])
    return base


def _check_ladders(spec) -> None:
    """A random ladder the options give can be drawn (else the option's error)."""
    if spec.ladders:
        try:
            spec.ladder(0)
        except ValueError as err:
            field, _, message = str(err).partition(": ")
            raise typer.BadParameter(message, param_hint=f"--{field}") from None


def _row_line(row: dict) -> str:
    if row["kind"] == "grid":
        return (f"{'ok' if row['success'] else '--'} gap {row['gap']:.3f} rise "
                f"{row['rise']:+.3f} seed {row['seed']}: {row['trials']} trials, rails "
                f"{row['rails']}")
    if "error" in row:
        return f"-- ladder {row['ladder']}: stopped on an error: {row['error']}"
    ok = sum(m["learned"] for m in row["moves"])
    return (f"{'ok' if row['learned'] else '--'} ladder {row['ladder']}: {ok}/"
            f"{len(row['moves'])} moves learned, {sum(m['trials'] for m in row['moves'])} "
            f"trials, replay {row['replay_moves']} moves{', fell' if row['fell'] else ''}")


def _summary(done) -> None:
    grid, lad = done.doc["grid"]["summary"], done.doc["ladders"]["summary"]
    console = stdout()
    if done.grid:
        console.print(f"first move: {grid['learned']} of {grid['runs']} runs learned; trials "
                      f"{_spread(grid['trials'])}; rails acted {grid['rails']} times in "
                      f"{grid['runs_with_rails']} runs", soft_wrap=True)
    if done.ladders:
        console.print(f"random ladders: {lad['learned']} of {lad['ladders']} learned every "
                      f"move, {lad['crossed']} crossed by the replay; {lad['moves_learned']} "
                      f"of {lad['moves']} moves learned, trials a move {_spread(lad['trials'])}"
                      f"; rails acted {lad['rails']} times", soft_wrap=True)
        along = ", ".join(f"{m['move']}: {m['learned']}/{m['moves']}"
                          + (f" ({m['trials']['median']:g})" if m["trials"] else "")
                          for m in lad["by_move"])
        console.print(f"moves learned by move index (median trials): {along}",
                      soft_wrap=True)
        for row in (r for r in done.ladders if "error" in r):
            console.print(f"ladder {row['ladder']} stopped on an error (--resume runs it "
                          f"again): {row['error']}", soft_wrap=True, markup=False)
    console.print(f"wrote {done.out / 'envelope.json'} and {done.out / 'envelope.png'}",
                  soft_wrap=True)


def _spread(spread: dict | None) -> str:
    return "-" if spread is None else f"median {spread['median']:g}, worst {spread['worst']:g}"
