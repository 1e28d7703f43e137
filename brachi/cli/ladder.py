"""`brachi ladder random`: a seeded random ladder file (`brachi.config.random_ladder`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, fail, span

EXAMPLE = ("brachi ladder random --seed 3 --bars 12 --out ladder.yaml && "
           "brachi learn irregular --ladder ladder.yaml")

app = typer.Typer(name="ladder", help="Ladder files: make one to learn or cross.",
                  epilog=f"Example: `{EXAMPLE}`", no_args_is_help=True,
                  rich_markup_mode="markdown")


@app.command(epilog=f"Example: `{EXAMPLE}`")
def random(
    seed: Annotated[int, typer.Option(min=0, help="Seeds numpy's generator: the same seed, "
                                      "the same ladder.", show_default=False)],
    bars: Annotated[int, typer.Option(min=2, max=64, help="Number of bars.")] = 12,
    gaps: Annotated[str, typer.Option(metavar="LOW:HIGH", help="m: each gap drawn uniformly "
                                      "in LOW-HIGH (within a ladder's 0.2-1.0).")] = "0.30:0.50",
    rise: Annotated[float, typer.Option(help="m: each rise drawn within +-RISE.")] = 0.08,
    band: Annotated[float, typer.Option(help="m: every bar within +-BAND of bar 0's height "
                                        "(the rise drawn where that allows).")] = 0.08,
    height: Annotated[float, typer.Option(help="m: bar 0's height.")] = 2.0,
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="The ladder file to write (not overwritten); default: standard "
        "output.", show_default=False)] = None,
) -> None:
    """Write a random ladder file (`ladder:` alone, one bar a line with its gap and rise),
    for `brachi learn SCENARIO --ladder FILE` and `brachi replay RUN_DIR --ladder FILE`.

    Bar 0 at y = 0 and HEIGHT; each next bar a gap further along y and a rise up (a drop when
    negative), both rounded to the mm; the robot starts at bar 0, its first target bar 1.
    """
    from brachi.config.random_ladder import ladder_yaml, random_ladder
    from brachi.runs.atomic import write_atomic

    low_high = span(gaps, "--gaps")
    try:
        ladder = random_ladder(seed, bars, low_high, rise, band, height)
    except ValueError as err:
        field, _, message = str(err).partition(": ")
        fail(f"--{field.split('[')[0].split(' ')[0]}:1:1: {field}: {message}")
    text = ladder_yaml(ladder, (
        f"brachi ladder random --seed {seed} --bars {bars} --gaps {gaps} --rise {rise:g} "
        f"--band {band:g} --height {height:g}\n"
        f"gaps {low_high[0]:g}-{low_high[1]:g} m, rises within +-{rise:g} m, every bar within "
        f"+-{band:g} m of bar 0"))
    if out is None:
        typer.echo(text, nl=False)
        return
    if out.exists() or out.is_symlink():
        fail(f"{out}:1:1: exists: give another --out (a ladder file is not overwritten)")
    with config_errors():
        write_atomic(out, text)
    typer.echo(f"wrote {out} ({bars} bars, seed {seed})", err=True)
