"""What brachi ships: the robot model (and facts read from it without MuJoCo), and the
behaviour and scenario files.

The behaviour and scenario files live in a clone at its top, ``behaviours/`` and
``scenarios/``, and are installed as the packages ``brachi.assets.behaviours`` and
``brachi.assets.scenarios`` (pyproject.toml maps them), so that an installed brachi finds
them in any folder: ``brachi learn overhand`` (a shipped scenario by name),
``brachi.load("overhand")``, the Gymnasium ids, ``brachi examples DIR`` (a copy to edit).
"""

from __future__ import annotations

import functools
import importlib.resources
import os
import shutil
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

__all__ = ["ROBOT_XML", "CogLayout", "cog_layout", "cog_markers", "copy_examples",
           "joint_ranges", "marker_names", "shipped_files", "shipped_scenario",
           "shipped_scenarios"]

ASSETS = Path(__file__).parent
ROBOT_XML = ASSETS / "gorilla_ii" / "gorilla_ii.xml"
SHIPPED = ("behaviours", "scenarios")  # the packages of shipped YAML files, in brachi.assets


def _folder(kind: str) -> Path:
    """The folder of the shipped `kind` ("behaviours" or "scenarios"): the package's files
    where brachi is installed, the clone's own folder in an editable install."""
    return Path(str(importlib.resources.files(f"brachi.assets.{kind}")))


def shipped_scenarios() -> list[str]:
    """The names of the shipped scenarios ("overhand", ...), sorted."""
    return sorted(p.stem for p in _folder("scenarios").glob("*.yaml"))


def shipped_scenario(name: str) -> Path:
    """The shipped scenario file called `name` (with or without ".yaml"). FileNotFoundError
    naming the shipped ones when there is none of that name."""
    path = _folder("scenarios") / f"{name.removesuffix('.yaml')}.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"no shipped scenario {name!r}; the shipped ones: "
                                f"{', '.join(shipped_scenarios())}")
    return path


def scenario_file(path: str | os.PathLike[str]) -> str:
    """`path` as given, or, when no such file exists and it is a bare name (no folder, no
    suffix other than .yaml), the shipped scenario of that name if there is one."""
    given = os.fspath(path)
    bare = os.sep not in given and "/" not in given and Path(given).suffix in ("", ".yaml")
    if os.path.exists(given) or not bare:
        return given
    try:
        return str(shipped_scenario(given))
    except FileNotFoundError:
        return given


def shipped_files() -> list[tuple[str, Path]]:
    """Every shipped YAML file: (its path relative to the folder it ships in, e.g.
    "scenarios/ladders/irregular-b.yaml", its file)."""
    files = []
    for kind in SHIPPED:
        folder = _folder(kind)
        files += [(f"{kind}/{p.relative_to(folder).as_posix()}", p)
                  for p in sorted(folder.rglob("*.yaml"))]
    return files


def copy_examples(dest: str | os.PathLike[str]) -> list[Path]:
    """Copy every shipped behaviour and scenario file into `dest` (behaviours/ and
    scenarios/ beside each other, so the scenarios' relative paths hold); the files
    written. FileExistsError, before anything is copied, when one of them exists there."""
    dest = Path(dest)
    targets = [(dest / relative, source) for relative, source in shipped_files()]
    there = [str(target) for target, _ in targets if target.exists()]
    if there:
        raise FileExistsError(f"{there[0]} exists ({len(there)} of the {len(targets)} files "
                              "would be overwritten): give an empty or new folder")
    for target, source in targets:
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
    return [target for target, _ in targets]


@functools.cache
def joint_ranges(xml: Path = ROBOT_XML) -> dict[str, tuple[float, float]]:
    """Actuated hinge joint name -> (lower, upper) range in rad, in file order."""
    root = ET.parse(xml).getroot()
    ranges = {}
    for joint in root.iter("joint"):
        if joint.get("type", "hinge") != "hinge" or "range" not in joint.attrib:
            continue
        lo, hi = (float(v) for v in joint.get("range").split())
        ranges[joint.get("name")] = (lo, hi)
    return ranges


@dataclass(frozen=True)
class CogLayout:
    """The segments of the paper's centre-of-gravity estimate on this robot, by name: each
    (marker a, marker b, the bodies whose mass it carries) in `segments`; the legs, which
    move together, in `legs` as (marker a, marker b, the left leg's bodies, the right's),
    placed by the left leg's markers and carried to the right along the shoulder line
    (`lateral`: its two markers). `brachi.sim.cog_model` weighs them on the compiled model."""

    segments: tuple[tuple[str, str, tuple[str, ...]], ...]
    legs: tuple[tuple[str, str, tuple[str, ...], tuple[str, ...]], ...]
    lateral: tuple[str, str] = ("shoulder_l", "shoulder_r")


def cog_layout(free_hand: str) -> CogLayout:
    """The paper's three assumptions on this robot: the supporting arm's elbow straight (the
    whole arm one segment, hand to shoulder), the free arm in two, trunk and head one
    segment (pelvis to neck), both legs moving together. free_hand: "left" or "right"."""
    if free_hand not in ("left", "right"):
        raise ValueError(f"free_hand must be 'left' or 'right', got {free_hand!r}")
    f, s = ("l", "r") if free_hand == "left" else ("r", "l")
    return CogLayout(
        segments=((f"hand_{s}", f"shoulder_{s}", (f"upper_arm_{s}", f"forearm_{s}", f"hand_{s}")),
                  (f"shoulder_{f}", f"elbow_{f}", (f"upper_arm_{f}",)),
                  (f"elbow_{f}", f"hand_{f}", (f"forearm_{f}", f"hand_{f}")),
                  ("pelvis", "neck", ("torso",))),
        legs=(("pelvis", "knee_l", ("thigh_l",), ("thigh_r",)),
              ("knee_l", "ankle_l", ("shank_l", "foot_l"), ("shank_r", "foot_r"))))


def cog_markers(free_hand: str) -> tuple[str, ...]:
    """Every marker the centre-of-gravity estimate reads, in first-use order."""
    layout = cog_layout(free_hand)
    names = [m for a, b, *_ in (*layout.segments, *layout.legs) for m in (a, b)]
    return tuple(dict.fromkeys([*names, *layout.lateral]))


@functools.cache
def marker_names(xml: Path = ROBOT_XML) -> list[str]:
    """Sites of class 'marker': the points a tracker can follow."""
    root = ET.parse(xml).getroot()
    return [s.get("name") for s in root.iter("site") if s.get("class") == "marker"]
