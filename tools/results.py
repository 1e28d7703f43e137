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
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path

import results_tables as tables

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


@dataclass(frozen=True)
class Section:
    """A part of docs/results.md: its title, the commands that make its folders (run in the
    project's folder, `{runs}` the runs folder), the files whose presence means they ran, how
    its table is made from them, and the figures copied from the runs folder into docs/."""

    key: str
    title: str
    about: str
    commands: tuple[str, ...]
    made: tuple[str, ...]
    table: Callable[[Path], list[str]]
    figures: tuple[tuple[str, str, str], ...] = ()  # (in the runs folder, in docs/, caption)


def _learn_replay(names: Iterable[str], scenario: Callable[[str], str] = str
                  ) -> tuple[str, ...]:
    return tuple(c for n in names for c in (
        f"brachi learn {scenario(n)} --out {{runs}}/{n} --no-report",
        f"brachi replay {{runs}}/{n} --no-video"))


HANG = {"continuous": "continuous", "irregular": "irregular", "long": "long",
        "sidehand_continuous": "sidehand_continuous",
        "irregular_tolerance": "irregular, `continuous.success=catch_and_tolerance`, "
                               "`continuous.attempts=4`"}
TOLERANCE = ("brachi learn irregular --set continuous.success=catch_and_tolerance "
             "--set continuous.attempts=4 --out {runs}/irregular_tolerance --no-report")
OTHER_LADDER = ("brachi replay {runs}/irregular --ladder scenarios/ladders/irregular-b.yaml "
                "--out {runs}/irregular/replay-b --no-video")
SWING = {"swing": "swing", "swing_irregular": "swing_irregular",
         "swing_sidehand": "swing_sidehand"}
COMPARE = ("brachi compare scenarios/overhand.yaml --learners newton,jacobian,cma,bo --seeds 3 "
           "--noise on --out {runs}/compare")
LEARNERS = ("newton", "jacobian", "broyden", "affine", "damped", "fdls", "cma", "bo")
TASKS = {"every-learner": ("the shipped task", ""),
         "spacing-0.34": ("spacing -15 %", "ladder.spacing=0.34"),
         "spacing-0.368": ("spacing -8 %", "ladder.spacing=0.368"),
         "spacing-0.432": ("spacing +8 %", "ladder.spacing=0.432"),
         "spacing-0.46": ("spacing +15 %", "ladder.spacing=0.46"),
         "mass-0.9": ("mass x0.9", "robot.mass_scale=0.9"),
         "mass-1.1": ("mass x1.1", "robot.mass_scale=1.1")}


def _task(name: str, change: str) -> str:
    if not change:
        return f"brachi compare scenarios/overhand.yaml --seeds 10 --noise on --out {{runs}}/{name}"
    return (f"brachi compare scenarios/overhand.yaml --seeds 10 --noise on --learners "
            f"{','.join(LEARNERS[:6])} --set {change} --out {{runs}}/{name}")


SWEEP = ("brachi sweep scenarios/sweeps/overhand-robustness.yaml --out {runs}/robustness "
         "--workers 2")

SECTIONS = [
    Section("first-moves", "first moves",
            "The first move from rest, bar 0 to bar 1 of a level ladder 0.40 m apart, as the "
            "shipped files learn it: how far the untuned motion (every coefficient 1) misses, "
            "the cost (the errors over their tolerances, [learners.md](learners.md)) and the "
            "free hand's closest approach to the bar's axis at each step's current point, the "
            "safety rails that acted, and what the physics did at the catches.",
            tuple(f"brachi learn {n} --out {{runs}}/{n} --no-report" for n in tables.FIRST_MOVES),
            tuple(f"{n}/result.json" for n in tables.FIRST_MOVES), tables.first_moves),
    Section("ladders", "along a ladder",
            "The shipped scenarios of the hang gait (`continuous.gait: hang`, the paper's) that "
            "learn moves one after another, each from where the one before left the robot, "
            "then `brachi replay` from rest in one simulation; and the irregular ladder learned "
            "into tolerance, and its moves replayed on another ladder "
            "([design.md](design.md#continuous-locomotion)).",
            _learn_replay(list(HANG)[:4]) + (TOLERANCE, "brachi replay {runs}/irregular_tolerance "
                                             "--no-video", OTHER_LADDER),
            (*(f"{n}/replay/replay.json" for n in HANG), "irregular/replay-b/replay.json"),
            tables.ladders(HANG, {"irregular/replay-b/replay.json": "irregular's moves on "
                                  "`scenarios/ladders/irregular-b.yaml`"})),
    Section("swing", "the swing gait",
            "The shipped scenarios of the swing gait (`continuous.gait: swing`): a move starts "
            "at the catch before it, both hands holding "
            "([design.md](design.md#the-swing-gait)). Against the hang gait's rows above "
            "(long.yaml has the same 31-bar ladder as swing.yaml, irregular.yaml that of "
            "swing_irregular.yaml).",
            _learn_replay(SWING), tuple(f"{n}/replay/replay.json" for n in SWING),
            tables.ladders(SWING)),
    Section("compare", "learners compared",
            "The paper's rule, the learner that keeps its W, and two baselines on the first "
            "over-hand move, over seeds with 2 mm of tracker noise "
            "([learners.md](learners.md#comparing-learners) says what each column counts).",
            (COMPARE,), ("compare/compare.json",), tables.compare),
    Section("tasks", "learners over the robustness set",
            "Every learner on the shipped over-hand task, and the model-based learners with "
            "`fdls` on the tasks of issue 13's robustness set, 10 seeds each, 2 mm of tracker "
            "noise, a budget of 60 trials. Each cell: the success rate, and the median trials "
            "to a held catch with every index in tolerance, of any role (a probe's too).",
            tuple(_task(name, change) for name, (_, change) in TASKS.items()),
            tuple(f"{name}/compare.json" for name in TASKS),
            tables.tasks({name: label for name, (label, _) in TASKS.items()}, LEARNERS),
            (("every-learner/compare.png", "compare-overhand-noise.png",
              "The cost against trial on the shipped task, a colour per learner (the run's "
              "`compare.png`):"),)),
    Section("robustness", "the robustness sweep",
            "`scenarios/sweeps/overhand-robustness.yaml`: bar spacing -15 %, -8 %, 0, +8 %, "
            "+15 % against robot mass x0.9, x1, x1.1 and tracker noise off and 2 mm, the "
            "paper's rule and `jacobian`, 3 seeds: 180 learn runs, each within the 25 trials of "
            "the paper's 5 steps. Issue 13's set: spacing -15/-8/+8/+15 %, mass x0.9/x1.1, "
            "2 mm noise over 3 seeds (9 cells; a noise-free cell counted once, its repeats "
            "being the same run); the grid: all 90 cells of a learner "
            "([commands.md](commands.md#robustness-sweeps)).",
            (SWEEP,), ("robustness/sweep.json",), tables.robustness,
            (("robustness/success_map.png", "overhand-robustness-success-map.png", ""),)),
    Section("speed", "speed",
            "How fast, from one run of the benchmark on this project's 2-core machine, shared "
            "with other jobs ([speed.md](speed.md) says what each figure measures and why it "
            "moves from run to run).",
            ("python benchmarks/bench.py --json {runs}/bench.json",),
            ("bench.json",), tables.speed),
]


def _versions() -> str:
    return ", ".join(f"{name} {version(dist)}" for name, dist in
                     (("brachi", "brachi"), ("MuJoCo", "mujoco"), ("dm_control", "dm-control")))


def _log(runs: Path) -> dict:
    path = runs / "commands.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}


def _output(args: list[str]) -> Path:
    """Where a command writes: its --out or --json, else (brachi replay) RUN_DIR/replay."""
    for flag in ("--out", "--json"):
        if flag in args:
            return ROOT / args[args.index(flag) + 1]
    return ROOT / args[2] / "replay"


def _run(section: Section, runs: Path) -> None:
    """Run the section's commands whose output is not there yet, in turn; commands.json in
    the runs folder keeps each one's wall time and the versions it ran with."""
    for command in section.commands:
        text = command.format(runs=runs)
        args = shlex.split(text)
        if _output(args).exists():
            print(f"(there already) {text}", file=sys.stderr, flush=True)
            continue
        print(f"$ {text}", file=sys.stderr, flush=True)
        if args[0] == "brachi":
            args = [sys.executable, "-m", "brachi", *args[1:]]
        elif args[0] == "python":
            args = [sys.executable, *args[1:]]
        start = time.perf_counter()
        subprocess.run(args, cwd=ROOT, check=False)
        seconds = time.perf_counter() - start
        print(f"({seconds:.0f} s)", file=sys.stderr, flush=True)
        log = _log(runs)
        log[command] = {"seconds": round(seconds, 1), "versions": _versions()}
        (runs / "commands.json").write_text(json.dumps(log, indent=1) + "\n", encoding="utf-8")


def _took(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


def _stamp(section: Section, runs: Path) -> str:
    log = _log(runs)
    made = []
    for command in section.commands:
        took = f" ({_took(log[command]['seconds'])})" if command in log else ""
        made.append(f"`{command.format(runs='runs/results')}`{took}")
    versions = {log[c]["versions"] for c in section.commands if c in log} or {_versions()}
    timed = any(c in log for c in section.commands)
    return (f"Made by {'; '.join(made)}, on {' / '.join(sorted(versions))}, then "
            f"`python tools/results.py`{'; the times are wall times on this machine' * timed}.")


def _section(section: Section, runs: Path) -> list[str]:
    lines = [f"## {section.title[0].upper()}{section.title[1:]}", "", section.about, ""]
    if not all((runs / f).exists() for f in section.made):
        missing = [f for f in section.made if not (runs / f).exists()]
        return lines + [f"(not measured: no {', '.join(missing)} in the runs folder)", "",
                        _stamp(section, runs), ""]
    lines += section.table(runs)
    for source, name, caption in section.figures:
        if (runs / source).exists():
            shutil.copyfile(runs / source, DOCS / name)
            if f"({name})" not in "\n".join(lines):
                lines += ["", caption, "", f"![{section.title}]({name})"]
    return lines + ["", _stamp(section, runs), ""]


def write(runs: Path, sections: list[Section], out: Path) -> None:
    lines = ["# Measured results", "",
             "Every table here is made by `python tools/results.py` from the run folders its "
             "commands write (into `runs/results`); delete a section's folders and run it "
             "again to measure that section anew (`--only SECTION`). What each figure means: "
             "[design.md](design.md), [commands.md](commands.md), [learners.md](learners.md), "
             "[speed.md](speed.md).", ""]
    lines += [f"- [{s.title[0].upper()}{s.title[1:]}](#{s.title.replace(' ', '-')})"
              for s in sections] + [""]
    for section in sections:
        lines += _section(section, runs)
    out.write_text("\n".join(lines), encoding="utf-8")
    print(f"wrote {out}", file=sys.stderr)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=Path, default=ROOT / "runs" / "results")
    parser.add_argument("--only", nargs="+", metavar="SECTION",
                        choices=[s.key for s in SECTIONS], help="these sections alone")
    parser.add_argument("--write-only", action="store_true",
                        help="run nothing: the tables from the folders already there")
    parser.add_argument("--out", type=Path, default=DOCS / "results.md")
    args = parser.parse_args(argv)
    args.runs.mkdir(parents=True, exist_ok=True)
    chosen = [s for s in SECTIONS if not args.only or s.key in args.only]
    for section in chosen:
        if not args.write_only and not all((args.runs / f).exists() for f in section.made):
            _run(section, args.runs)
    write(args.runs, SECTIONS, args.out)


if __name__ == "__main__":
    main()
