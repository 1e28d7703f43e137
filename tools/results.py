"""docs/results.md from run folders: every measured table of brachi's docs, each stamped with
the commands that made it and the versions it ran on.

    python tools/results.py                    # run what is missing into runs/results, write
    python tools/results.py --only first-moves ladders
    python tools/results.py --write-only       # the tables from the folders already there

Each section names the commands it needs (`brachi learn`, `brachi replay`, a study script);
their outputs go into the runs folder (`--runs`, default runs/results) and are reused when
present, so a section is measured again by deleting its folder. The tables are made from the
files those commands write (result.json, replay.json, a study's JSON) and nothing else.
"""

from __future__ import annotations

import argparse
import json
import shlex
import statistics
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Section:
    """A part of docs/results.md: its title, the commands that make its folders (run in the
    runs folder, `{runs}` its path), the files whose presence means they ran, and how its
    table is made from them."""

    key: str
    title: str
    about: str
    commands: tuple[str, ...]
    made: tuple[str, ...]
    table: Callable[[Path], list[str]]


def _cell(value: object, digits: int = 3) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}" if abs(value) < 1e4 else f"{value:.0f}"
    return str(value)


def _rows(header: list[str], rows: list[list[object]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in rows]
    return lines


def _result(folder: Path) -> dict:
    return json.loads((folder / "result.json").read_text(encoding="utf-8"))


def first_moves(runs: Path) -> list[str]:
    rows = []
    for name in ("overhand", "sidehand"):
        doc = _result(runs / name)
        trials = doc["trials"]
        current = [t["cost"] for t in trials if t["role"] == "current"]
        last = trials[-1]
        rows.append([name, doc["learner"], trials[0]["closest_approach"],
                     "yes" if doc["success"] else "no", doc["n_trials"], doc["steps"],
                     " -> ".join(f"{c:.3g}" for c in current), doc["rail_events"],
                     last["bar_to_bar"], last["approach_speed"], last["catch_work"],
                     last["catch_peak_force"]])
    return _rows(["scenario", "learner", "untuned miss (m)", "learned", "trials", "steps",
                  "cost at each step", "rail events", "bar to bar (s)",
                  "catch speed (m/s)", "catch work (J)", "peak wrist force (N)"], rows)


CONTINUOUS = ("continuous", "irregular", "long", "sidehand_continuous")


def along_a_ladder(runs: Path) -> list[str]:
    rows = []
    for name in CONTINUOUS:
        doc = _result(runs / name)
        moves = doc.get("moves") or []
        trials = [m["n_trials"] for m in moves]
        replay = json.loads((runs / name / "replay" / "replay.json").read_text())
        rows.append([name, len(moves), sum(m["success"] for m in moves),
                     sum(bool(m["within_tolerance"]) for m in moves),
                     statistics.median(trials) if trials else None, sum(trials),
                     sum(m["rail_events"] for m in moves),
                     f"{replay['moves_completed']} of {len(replay['moves'])}",
                     "yes" if replay["fell"] else "no", replay.get("mean_speed_y")])
    return _rows(["scenario", "later moves", "caught and held", "learned (in tolerance)",
                  "trials per later move (median)", "trials (total)", "rail events",
                  "replay: moves caught", "fell", "mean speed (m/s)"], rows)


def speed(runs: Path) -> list[str]:
    doc = json.loads((runs / "bench.json").read_text())
    keys = [("engine_ratio", "a trial (C engine) against a bare mj_step loop"),
            ("gym_ratio", "the Gymnasium environment at 50 Hz against the bare loop"),
            ("threads_speedup", "a learning step's trials on the threads against one"),
            ("learn_default_s", "`brachi learn overhand --no-report`, s wall"),
            ("learn_workers1_s", "the same with `--workers 1`, s wall")]
    return _rows(["figure", "what", "value"],
                 [[f"`{k}`", what, doc.get(k)] for k, what in keys if k in doc])


SECTIONS = [
    Section("first-moves", "first moves",
            "The first move from rest, bar 0 to bar 1 of a level ladder 0.40 m apart, as the "
            "shipped files learn it: how far the untuned motion (every coefficient 1) misses, "
            "the cost (the errors over their tolerances) at each step's current point, the "
            "safety rails that acted, and what the physics did at the catch.",
            tuple(f"brachi learn {n} --out {{runs}}/{n} --no-report" for n in
                  ("overhand", "sidehand")),
            ("overhand/result.json", "sidehand/result.json"), first_moves),
    Section("ladders", "along a ladder",
            "The shipped scenarios that learn moves one after another, each from where the one "
            "before left the robot, then `brachi replay` from rest in one simulation.",
            tuple(c for n in CONTINUOUS for c in (
                f"brachi learn {n} --out {{runs}}/{n} --no-report",
                f"brachi replay {{runs}}/{n} --no-video")),
            tuple(f"{n}/replay/replay.json" for n in CONTINUOUS), along_a_ladder),
    Section("speed", "speed",
            "How fast, from one run of the benchmark on this project's 2-core machine "
            "(docs/speed.md says what each figure measures).",
            ("python benchmarks/bench.py --json {runs}/bench.json",),
            ("bench.json",), speed),
]


def _run(section: Section, runs: Path) -> None:
    for command in section.commands:
        text = command.format(runs=runs)
        print(f"$ {text}", file=sys.stderr, flush=True)
        args = shlex.split(text)
        if args[0] == "brachi":
            args = [sys.executable, "-m", "brachi", *args[1:]]
        elif args[0] == "python":
            args = [sys.executable, *args[1:]]
        subprocess.run(args, cwd=ROOT, check=False)


def _stamp(section: Section) -> str:
    commands = "; ".join(f"`{c.format(runs='runs/results')}`" for c in section.commands)
    versions = ", ".join(f"{name} {version(dist)}" for name, dist in
                         (("brachi", "brachi"), ("MuJoCo", "mujoco"),
                          ("dm_control", "dm-control")))
    return f"Made by {commands} ({versions}), then `python tools/results.py`."


def write(runs: Path, sections: list[Section], out: Path) -> None:
    lines = ["# Measured results", "",
             "Every table here is made by `python tools/results.py` from the run folders its "
             "commands write (into `runs/results`); run it again to measure anew. What each "
             "figure means: [design.md](design.md), [commands.md](commands.md), "
             "[speed.md](speed.md).", ""]
    for section in sections:
        lines += [f"## {section.title[0].upper()}{section.title[1:]}", "", section.about, ""]
        if all((runs / f).exists() for f in section.made):
            lines += section.table(runs)
        else:
            lines.append("(not measured: its commands have not run)")
        lines += ["", _stamp(section), ""]
    out.write_text("\n".join(lines), encoding="utf-8")
    print(f"wrote {out}", file=sys.stderr)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=Path, default=ROOT / "runs" / "results")
    parser.add_argument("--only", nargs="+", metavar="SECTION",
                        choices=[s.key for s in SECTIONS], help="these sections alone")
    parser.add_argument("--write-only", action="store_true",
                        help="run nothing: the tables from the folders already there")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "results.md")
    args = parser.parse_args(argv)
    args.runs.mkdir(parents=True, exist_ok=True)
    chosen = [s for s in SECTIONS if not args.only or s.key in args.only]
    for section in chosen:
        if not args.write_only and not all((args.runs / f).exists() for f in section.made):
            _run(section, args.runs)
    write(args.runs, SECTIONS, args.out)


if __name__ == "__main__":
    main()
