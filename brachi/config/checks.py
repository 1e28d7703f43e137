"""Checks across a file and the robot, and across a scenario and its behaviour tree: joints
and their ranges, markers, onsets inside their windows, one coordinator that releases the
free hand, coefficients that some behaviour names."""

from __future__ import annotations

import math
from collections.abc import Sequence

from brachi.assets import cog_markers, joint_ranges, marker_names
from brachi.config.errors import Problem
from brachi.config.models import BehaviourTree, Scenario
from brachi.config.tree import ONSET_MARGIN, timing_names, timing_range
from brachi.config.yamldoc import Document, hint

__all__ = ["check_behaviour", "check_runnable", "check_scenario", "coefficient_problems"]


def _outside(angle: float, joint: str, lo: float, hi: float) -> str:
    return f"angle {angle:g} rad is outside the range of joint '{joint}' [{lo:g}, {hi:g}] rad"


def check_behaviour(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """Joints named in ``joint_groups`` and ``posture`` exist on the robot, and every knot
    angle and posture angle (rad) lies inside the range of each joint it drives."""
    ranges = joint_ranges()
    known = list(ranges)
    problems = []
    for joint, angle in tree.posture.items():
        path = f"posture.{joint}"
        if joint not in ranges:
            problems.append(doc.problem(path, f"unknown joint '{joint}'" + hint(joint, known),
                                        key=True))
        elif not ranges[joint][0] <= angle <= ranges[joint][1]:
            problems.append(doc.problem(path, _outside(angle, joint, *ranges[joint])))
    for group, channels in tree.joint_groups.items():
        for channel, joints in channels.items():
            for i, joint in enumerate(joints):
                if joint not in ranges:
                    problems.append(doc.problem(f"joint_groups.{group}.{channel}.{i}",
                                                f"unknown joint '{joint}'" + hint(joint, known)))
    problems.extend(_onsets_outside(tree, doc))
    for cname, coord in tree.coordinators.items():
        drivers: dict[str, str] = {}  # joint -> "behaviour.channel" driving it in this window
        for bname, beh in coord.behaviours.items():
            channels = tree.joint_groups[beh.group]
            for channel, joints in channels.items():
                for joint in joints:
                    here = f"{bname}.{channel}"
                    if joint in drivers:
                        problems.append(doc.problem(
                            f"coordinators.{cname}.behaviours.{bname}.group",
                            f"joint '{joint}' would be driven by both {drivers[joint]} and "
                            f"{here} in coordinator '{cname}'"))
                    drivers.setdefault(joint, here)
            for i, knot in enumerate(beh.knots):
                for channel, angle in knot.angles.items():
                    for joint in channels.get(channel, []):
                        lo, hi = ranges.get(joint, (-math.inf, math.inf))
                        if not lo <= angle <= hi:
                            path = f"coordinators.{cname}.behaviours.{bname}.knots.{i}.{channel}"
                            problems.append(doc.problem(path, _outside(angle, joint, lo, hi)))
                            break
    return problems


def _onsets_outside(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """Each timing coefficient's onset lies inside its coordinator's window (Eq. 2 would
    otherwise clamp it silently, and the file would not say what runs)."""
    problems = []
    for cname, (t0, t1) in tree.windows().items():
        margin = ONSET_MARGIN * (t1 - t0)
        lo, hi = margin, t1 - t0 - margin
        for bname, beh in tree.coordinators[cname].behaviours.items():
            onset = beh.onset_time
            if beh.timing is None or lo <= onset <= hi:
                continue
            path = f"coordinators.{cname}.behaviours.{bname}"
            what = "onset" if beh.onset is not None else "the default onset (the knots' middle)"
            problems.append(doc.problem(f"{path}.{'onset' if beh.onset is not None else 'timing'}",
                                        f"{what} {onset:g} s lies outside the window of "
                                        f"coordinator '{cname}' ({lo:.3g} to {hi:.3g} s from "
                                        "its start): "
                                        "Eq. 2 would clamp it; set `onset:` inside"))
    return problems


def check_runnable(tree: BehaviourTree, doc: Document) -> list[Problem]:
    """What a trial needs beyond a valid tree: exactly one coordinator releases the free hand
    (the locomotion that a catch ends)."""
    releasing = [c for c, coord in tree.coordinators.items() if coord.release == "free hand"]
    if not releasing:
        # point at the last release written (perhaps a file extending another), else the list
        written = [f"coordinators.{c}.release" for c in tree.coordinators
                   if f"coordinators.{c}.release" in doc.values]
        where = written[-1] if written else "coordinators"
        return [doc.problem(where, "no coordinator says 'release: free hand': a trial needs "
                            "one (the locomotion that reaches for the target bar)",
                            key=not written)]
    return [doc.problem(f"coordinators.{c}.release", f"only one coordinator may release the "
                        f"free hand ('{releasing[0]}' already does)") for c in releasing[1:]]


def _check_marker(doc: Document, path: str, marker: str, followed: Sequence[str],
                  markers: Sequence[str], points: Sequence[str] = ()) -> Problem | None:
    if marker in points:
        return None
    if marker not in markers:
        extra = ": use a robot marker, 'cog' or 'com'" if points else ""
        return doc.problem(path, f"unknown marker '{marker}'" + hint(marker, markers) + extra)
    if marker not in followed:
        return doc.problem(path, f"marker '{marker}' is not followed by the tracker: add it "
                           "to tracker.markers")
    return None


def check_scenario(
    scenario: Scenario, doc: Document, tree: BehaviourTree | None = None
) -> list[Problem]:
    """Markers exist on the robot, are listed once, and every index reads a marker the tracker
    follows (or ``cog``/``com`` for a single ``of``); given the behaviour tree, every
    coefficient named is named by some behaviour, timing coefficients stay above 0 and the
    ladder has the bars the moves need."""
    problems = [*_marker_problems(scenario, doc), *_targets_problems(scenario, doc)]
    if tree is None:
        return problems
    return [*problems, *_timing_problems(scenario, doc, tree),
            *_coefficient_problems(scenario, doc, tree), *_ladder_problems(scenario, doc),
            *_continuous_problems(scenario, doc, tree)]


def _targets_problems(scenario: Scenario, doc: Document) -> list[Problem]:
    """Each `targets.change` (and `continuous.targets.change`) table changes an index the
    move it is for is learned to."""
    later = list(scenario.continuous.indices) or list(scenario.indices)
    problems = []
    for section, table, names, where in (
            ("targets", scenario.targets, list(scenario.indices), "indices"),
            ("continuous.targets", scenario.continuous.targets, later, "continuous.indices")):
        for name in table.change if table is not None else ():
            if name not in names:
                problems.append(doc.problem(
                    f"{section}.change.{name}", f"no index '{name}' in `{where}` to change "
                    "the target of" + hint(name, names), key=True))
    return problems


def _marker_problems(scenario: Scenario, doc: Document) -> list[Problem]:
    markers = marker_names()
    followed = scenario.tracker.markers
    problems = []
    for i, marker in enumerate(followed):
        if marker not in markers:
            problems.append(doc.problem(f"tracker.markers.{i}", f"unknown marker '{marker}'"
                                        + hint(marker, markers)))
        elif marker in followed[:i]:
            problems.append(doc.problem(f"tracker.markers.{i}",
                                        f"marker '{marker}' is listed twice"))
    later = scenario.continuous.indices
    for name, spec in later.items():
        if spec == "same" and name not in scenario.indices:
            problems.append(doc.problem(f"continuous.indices.{name}", f"`same`: no index "
                                        f"'{name}' in `indices`"
                                        + hint(name, list(scenario.indices))))
    for path, index in [*((f"indices.{n}.of", s) for n, s in scenario.indices.items()),
                        *((f"continuous.indices.{n}.of", s) for n, s in later.items()
                          if s != "same")]:
        if index.of == "cog":
            needed = [m for m in cog_markers(scenario.robot.free_hand) if m not in followed]
            found = [doc.problem(path, f"the tracker estimates 'cog' from the markers "
                                 f"{', '.join(cog_markers(scenario.robot.free_hand))}: add "
                                 f"{', '.join(needed)} to tracker.markers")] if needed else []
        elif isinstance(index.of, str):
            found = [_check_marker(doc, path, index.of, followed, markers, ("cog", "com"))]
        else:
            found = [_check_marker(doc, f"{path}.{j}", m, followed, markers)
                     for j, m in enumerate(index.of)]
        problems.extend(p for p in found if p is not None)
    return problems


def _timing_problems(scenario: Scenario, doc: Document, tree: BehaviourTree) -> list[Problem]:
    """Initial timing coefficients above 0 and where Eq. 2 moves their onset; learned ones
    bounded above 0."""
    timing = timing_names(tree)
    problems = []
    for name, value in scenario.coefficients.items():
        if name not in timing:
            continue
        low, high = timing_range(tree, name)  # past it Eq. 2 holds the onset at the margin
        if value <= 0:
            problems.append(doc.problem(f"coefficients.{name}", f"timing coefficient "
                                        f"'{name}' must be above 0 (Eq. 2), got {value:g}"))
        elif not low <= value <= high:
            problems.append(doc.problem(
                f"coefficients.{name}", f"timing coefficient '{name}' {value:g} would move its "
                f"onset past its window's margin, where Eq. 2 holds it: give a value in "
                f"[{low:.4g}, {high:.4g}]"))
    low = scenario.learning.bounds[0]
    learned_timing = [n for n in scenario.learning.coefficients if n in timing]
    if learned_timing and low <= 0:
        problems.append(doc.problem("learning.bounds.0", f"must be above 0: the timing "
                                    f"coefficient '{learned_timing[0]}' is learned (Eq. 2 needs "
                                    f"t > 0), got {low:g}"))
    return problems


def _coefficient_problems(scenario: Scenario, doc: Document,
                          tree: BehaviourTree) -> list[Problem]:
    """Every coefficient named (learned, later moves', initial) is some behaviour's, listed
    once, and a learned one starts inside learning.bounds."""
    known = tree.coefficient_names()
    problems = []
    for section in ("learning", "continuous"):
        seen: set[str] = set()
        for i, name in enumerate(getattr(scenario, section).coefficients):
            path = f"{section}.coefficients.{i}"
            if name not in known:
                problems.append(doc.problem(path, f"no behaviour names coefficient '{name}'"
                                            + hint(name, known)))
            elif name in seen:
                problems.append(doc.problem(path, f"coefficient '{name}' is listed twice"))
            seen.add(name)
    for name in scenario.coefficients:
        if name not in known:
            problems.append(doc.problem(f"coefficients.{name}", f"no behaviour names coefficient "
                                        f"'{name}'" + hint(name, known), key=True))
    low, high = scenario.learning.bounds
    for name in dict.fromkeys(scenario.learning.coefficients):
        value = scenario.coefficients.get(name, 1.0)
        if name in known and not low <= value <= high:
            # a learner would start from the bound instead, or a step's rail would move it
            given = f"coefficients.{name}" in doc.values
            what = f"{value:g}" if given else f"{value:g} (no initial value: 1)"
            problems.append(doc.problem(f"coefficients.{name}" if given else "learning.bounds",
                                        f"the learned coefficient '{name}' starts at {what}, "
                                        f"outside learning.bounds [{low:g}, {high:g}]"))
    return problems


def _ladder_problems(scenario: Scenario, doc: Document) -> list[Problem]:
    """The moves learned one after another fit the ladder's bars."""
    ladder, moves = scenario.ladder, scenario.continuous.moves
    problems = []
    if moves > 1 and ladder.start + moves > ladder.count - 1:
        problems.append(doc.problem("continuous.moves", f"{moves} moves from bar {ladder.start} "
                                    f"need {ladder.start + moves + 1} bars; the ladder has "
                                    f"{ladder.count}"))
    if moves > 1 and ladder.target != ladder.start + 1:
        problems.append(doc.problem("ladder.target", f"moves learned one after another start "
                                    f"with the move to the next bar, {ladder.start + 1}; got "
                                    f"{ladder.target}"))
    return problems


def _continuous_problems(scenario: Scenario, doc: Document,
                         tree: BehaviourTree) -> list[Problem]:
    """The secondary swing starts inside the tree, before the locomotion it leads into."""
    start = scenario.continuous.secondary_from
    locomotion = next((c.start for c in tree.coordinators.values()
                       if c.release == "free hand"), None)
    if start is None or locomotion is None or start <= locomotion:
        return []
    return [doc.problem("continuous.secondary_from", f"{start:g} s is after the locomotion's "
                        f"start ({locomotion:g} s of the tree): the secondary swing is the "
                        "tree's time up to it")]


def coefficient_problems(values: object, tree: BehaviourTree) -> list[tuple[str, str, bool]]:
    """(coefficient name, message, whether the name itself is wrong) of each way a mapping of
    coefficient values is not the tree's: a name no behaviour names, a value that is no
    finite number, a timing coefficient not above 0 or past where Eq. 2 moves its onset.
    ("", message, False) when `values` is no mapping of names to numbers."""
    if not isinstance(values, dict):
        return [("", f"must be a mapping of coefficient names to numbers, got "
                     f"{type(values).__name__}", False)]
    known, timing = tree.coefficient_names(), timing_names(tree)
    wrong = []
    for name, value in values.items():
        if not isinstance(name, str) or name not in known:
            wrong.append((str(name), f"no behaviour names coefficient '{name}'"
                          + hint(str(name), known), True))
        elif isinstance(value, bool) or not isinstance(value, int | float) or \
                not math.isfinite(value):
            wrong.append((name, f"must be a finite number, got {value!r}", False))
        elif name in timing:
            low, high = timing_range(tree, name)
            if value <= 0:
                wrong.append((name, f"timing coefficient '{name}' must be above 0 (Eq. 2), "
                              f"got {value:g}", False))
            elif not low <= value <= high:
                wrong.append((name, f"timing coefficient '{name}' {value:g} would move its "
                              f"onset past its window's margin, where Eq. 2 holds it (acting "
                              f"as {min(max(value, low), high):.4g}): give a value in "
                              f"[{low:.4g}, {high:.4g}]", False))
    return wrong
