"""`brachi replay`: continuous locomotion along the ladder with learned coefficients."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table


def replay(
    source: Annotated[Path, typer.Argument(
        metavar="RUN_DIR_or_learned.yaml", help="A run folder of `brachi learn`, or its "
        "learned.yaml.", show_default=False)],
    bars: Annotated[int | None, typer.Option(
        min=3, max=50, help="Bars on the ladder (moves = bars - 1); default the scenario's.",
        show_default=False)] = None,
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="Output folder; default RUN_DIR/replay.", show_default=False)] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", "-s", metavar="KEY=VALUE", help="Override a scenario value. Repeatable.",
        show_default=False)] = None,
    video: Annotated[bool, typer.Option("--video/--no-video",
                                        help="Render replay.gif/mp4 and strobe.png.")] = True,
) -> None:
    """Move bar to bar until the ladder ends, the robot misses or it falls.

    Writes replay.json (moves, moves_completed, fell) and, where offscreen rendering is
    available, replay.gif (replay.mp4 with an encoder) and strobe.png. Exits 0 when every move
    caught, 1 otherwise.
    """
    from brachi.cli import _config_errors, _stderr
    from brachi.learning.session import write_atomic
    from brachi.locomotion import ContinuousRunner
    from brachi.report.locomotion_media import VIDEO_FPS
    from brachi.run_folder import load_run

    overrides = list(set_ or ())
    if bars is not None:
        overrides.append(f"ladder.count={bars}")
    with _config_errors():
        scenario, tree, learned, periodic = load_run(source, overrides)
    run_dir = source if source.is_dir() else source.parent
    out = out or run_dir / "replay"
    out.mkdir(parents=True, exist_ok=True)
    moves = scenario.ladder.count - 1 - scenario.ladder.start
    runner = ContinuousRunner(scenario, tree)
    _stderr().print(f"replaying {moves} moves on a {scenario.ladder.count}-bar ladder ...")
    result = runner.run_moves(moves, first=learned, periodic=periodic,
                           frame_rate=VIDEO_FPS if video else 0.0, seed=scenario.seed)
    doc = {"scenario": scenario.name, **result.summary()}
    write_atomic(out / "replay.json", json.dumps(doc, indent=2) + "\n")
    console = Console()
    console.print(_moves_table(doc))
    console.print(f"moves completed {result.moves_completed} of {moves}, "
                  f"fell: {'yes' if result.fell else 'no'} ({result.stop_reason}); {out}",
                  soft_wrap=True)
    if video and result.frames is not None:
        from brachi.report.locomotion_media import write_media  # noqa: I001

        written, note = write_media(out, runner.model, result.frames, result.frame_times,
                                    (scenario.ladder.count - 1) * scenario.ladder.spacing,
                                    scenario.ladder.height)
        if written:
            console.print("wrote " + ", ".join(written))
        if note:
            _stderr().print(note, markup=False, soft_wrap=True)
    raise typer.Exit(0 if result.moves_completed == moves else 1)


def _moves_table(doc: dict) -> Table:
    table = Table(title="moves")
    for col in ("move", "bars", "hand", "release (s)", "catch (s)", "bar to bar (s)"):
        table.add_column(col, justify="right")
    for i, m in enumerate(doc["moves"], 1):
        catch = "missed" if m["catch_time"] is None else f"{m['catch_time']:.2f}"
        b2b = "-" if m["bar_to_bar"] is None else f"{m['bar_to_bar']:.2f}"
        table.add_row(str(i), f"{m['from_bar']} -> {m['to_bar']}", m["free_hand"],
                      f"{m['release_time']:.2f}", catch, b2b)
    return table
