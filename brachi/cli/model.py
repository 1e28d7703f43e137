"""`brachi model SCENARIO --xml FILE`: the compiled MJCF and the robot's numbers."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer

from brachi.cli.console import ScenarioArg, SetOption, config_errors, stdout
from brachi.config import load_scenario

EXAMPLE = "brachi model scenarios/overhand.yaml --xml build/overhand.xml"


def model(
    scenario: ScenarioArg,
    xml: Annotated[
        Path, typer.Option("--xml", help="Where to write the compiled MJCF.", show_default=False)
    ],
    set_: SetOption = None,
) -> None:
    """Write the scenario's compiled MJCF, check MuJoCo loads it, print the robot's numbers."""
    from brachi.envs.dm import build_task, export_xml, robot_mass, standing_height

    with config_errors():
        spec, tree = load_scenario(scenario, set_ or ())
    compiled = export_xml(build_task(spec, tree), xml)
    console = stdout()
    console.print(f"wrote {os.fspath(xml)}", markup=False)
    console.print(f"actuators: {compiled.nu}")
    console.print(f"total mass: {robot_mass(compiled):.2f} kg")
    console.print(f"standing height: {standing_height(compiled):.3f} m")
