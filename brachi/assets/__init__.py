"""Robot assets shipped with brachi, and facts read from them without MuJoCo."""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from pathlib import Path

ASSETS = Path(__file__).parent
ROBOT_XML = ASSETS / "gorilla_ii" / "gorilla_ii.xml"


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


@functools.cache
def marker_names(xml: Path = ROBOT_XML) -> list[str]:
    """Sites of class 'marker': the points a tracker can follow."""
    root = ET.parse(xml).getroot()
    return [s.get("name") for s in root.iter("site") if s.get("class") == "marker"]
