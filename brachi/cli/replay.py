"""`brachi replay`: continuous locomotion along the ladder with learned coefficients
(`brachi.jobs.replay_job`)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console
from rich.table import Table

from brachi.cli.console import config_errors, interruptible, stderr

if TYPE_CHECKING:
    from brachi.jobs.replay import ReplayJobResult

EXAMPLE = "brachi replay runs/continuous-20261212-120000 --bars 9"


def replay(
    source: Annotated[Path, typer.Argument(
        metavar="RUN_DIR_or_learned.yaml", help="A run folder of `brachi learn`, or its "
        "learned.yaml.", show_default=False)],
    bars: Annotated[int | None, typer.Option(
        min=2, max=64, help="The ladder's first BARS bars (a uniform ladder may also grow); "
        "moves = bars - 1 - start. Default: all of them.", show_default=False)] = None,
    ladder: Annotated[Path | None, typer.Option(
        help="Cross this file's `ladder:` (a scenario file, or one with only that key) "
        "instead of the run's, with the learned moves picked by hand, gap and rise: no new "
        "trials.", show_default=False)] = None,
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="Output folder; default RUN_DIR/replay.", show_default=False)] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", "-s", metavar="KEY=VALUE", help="Override a scenario value. Repeatable.",
        show_default=False)] = None,
    video: Annotated[bool, typer.Option("--video/--no-video",
                                        help="Render replay.gif/mp4 and strobe.png.")] = True,
    predict: Annotated[bool, typer.Option(
        "--predict", help="Predict each move's coefficients at its start from the skills "
        "(the run's skills.json), from what the robot measures there: no new trials.")] = False,
    skills: Annotated[list[Path] | None, typer.Option(
        "--skills", metavar="RUN_DIR", help="Predict from these runs' skills too (implies "
        "--predict). Repeatable.", show_default=False)] = None,
) -> None:
    """Move bar to bar until the ladder ends, the robot misses or it falls.

    Writes replay.json (moves, moves_completed, fell) and, where offscreen rendering is
    available, replay.gif (replay.mp4 with an encoder) and strobe.png. Exits 0 when every move
    caught, 1 otherwise.
    """
    from brachi.jobs import replay_job

    def starting(moves: int, count: int) -> None:
        stderr().print(f"replaying {moves} moves on a {count}-bar ladder ...")

    with config_errors(), interruptible(lambda: None):
        done = replay_job(source, bars=bars, out=out, overrides=tuple(set_ or ()), video=video,
                          on_start=starting, ladder=ladder,
                          skills=tuple(skills or ()) if predict or skills else None)
    _summary(done)
    raise typer.Exit(0 if done.success else 1)


def _summary(done: ReplayJobResult) -> None:
    """The moves' table, the replay's line, the moves predicted too far from every skill,
    the media written and the job's note (`brachi.jobs.replay_job`'s result)."""
    console = Console()
    console.print(_moves_table(done.doc))
    speed = done.doc.get("mean_speed_y")
    pace = done.doc.get("pace") or {}
    later = pace.get("periodic")
    console.print(f"moves completed {done.result.moves_completed} of {done.moves}, "
                  f"fell: {'yes' if done.result.fell else 'no'} ({done.result.stop_reason}); "
                  + (f"mean speed along the ladder {speed:.3f} m/s; " if speed else "")
                  + (f"later moves catch to catch {pace['catch_to_catch']['median']:.3f} s "
                     f"(median), cost of transport {later['cost_of_transport']:.2f} J/(kg m); "
                     if later else "")
                  + f"{done.out}", soft_wrap=True)
    far = [str(i) for i, m in enumerate(done.doc["moves"])
           if (m.get("prediction") or {}).get("flagged")]
    if far:
        stderr().print(f"moves {', '.join(far)}: predicted farther from every skill than "
                       "the model trusts (flagged in replay.json)", markup=False)
    if done.media:
        console.print("wrote " + ", ".join(done.media))
    if done.note:
        stderr().print(done.note, markup=False, soft_wrap=True)


def _moves_table(doc: dict) -> Table:
    table = Table(title="moves")
    for col in ("move", "bars", "hand", "gap (m)", "rise (m)", "coefficients of", "release (s)",
                "catch (s)", "bar to bar (s)"):
        table.add_column(col, justify="right")
    for i, m in enumerate(doc["moves"]):
        catch = "missed" if m["catch_time"] is None else f"{m['catch_time']:.2f}"
        b2b = "-" if m["bar_to_bar"] is None else f"{m['bar_to_bar']:.2f}"
        table.add_row(str(i), f"{m['from_bar']} -> {m['to_bar']}", m["free_hand"],
                      f"{m['gap']:.3f}", f"{m['rise']:+.3f}",
                      "skills" if "prediction" in m else f"move {m['coefficients_from']}",
                      f"{m['release_time']:.2f}", catch, b2b)
    return table
