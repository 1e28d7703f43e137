"""`brachi view SCENARIO_or_RUN_DIR`: watch a trial in MuJoCo's viewer (`brachi.views.player`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import config_errors, fail, stderr, stdout, trial_line

EXAMPLE = "brachi view runs/overhand-20250101-120000 --speed 0.5"


def view(
    source: Annotated[Path, typer.Argument(
        metavar="SCENARIO_or_RUN_DIR", help="A scenario YAML file (its untuned trial: every "
        "coefficient as the scenario sets it), or a run folder of `brachi learn` or its "
        "learned.yaml (the learned trial).", show_default=False)],
    set_: Annotated[list[str] | None, typer.Option(
        "--set", "-s", metavar="KEY=VALUE", help="Override a scenario value. Repeatable.",
        show_default=False)] = None,
    speed: Annotated[float, typer.Option(
        min=0.05, max=10.0, help="Playback speed, times real time.")] = 1.0,
    loop: Annotated[bool, typer.Option(
        "--loop/--no-loop", help="Start again at the end instead of holding the last frame.")
    ] = False,
) -> None:
    """Open MuJoCo's viewer on a trial and play it in real time (Space pauses, Backspace
    starts again; drag to turn the camera).

    The trial is run first, exactly as `brachi trial` runs it, and its caught/held line is
    printed. Needs a display; without one, exits 1 with a hint to render to files instead.
    """
    from brachi.jobs import view_source
    from brachi.views import player

    with config_errors():
        scenario, tree, values, what = view_source(source, tuple(set_ or ()))
    problem = player.viewer_problem()
    if problem:
        fail(f"brachi view: {problem}.\n{player.NO_DISPLAY_HINT}", code=1)

    from brachi.engine.trial import TrialRunner

    runner = TrialRunner(scenario, tree)
    result, rec = player.record(runner, values, scenario.seed)
    stdout().print(f"{scenario.name}, {what}: " + trial_line(result), soft_wrap=True,
                   markup=False)
    keys = player.Keys()
    try:
        handle = player.open_viewer(runner.model, runner.data, keys)
    except RuntimeError as err:
        fail(f"brachi view: the viewer could not open: {err}.\n{player.NO_DISPLAY_HINT}",
             code=1)
    stderr().print("playing; Space pauses, Backspace starts again, close the window to end",
                   markup=False)
    with handle:
        player.side_view(handle, scenario)
        try:
            player.play(handle, runner.model, runner.data, rec, speed=speed, loop=loop,
                        keys=keys)
        except KeyboardInterrupt:  # Ctrl-C in the terminal closes the window, like its button
            pass
