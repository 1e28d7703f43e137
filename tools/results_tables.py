"""The tables of docs/results.md, each made from the files of a run folder (result.json,
replay.json, compare.json, sweep.json, a benchmark's JSON) and nothing else. Every function
takes the runs folder and returns Markdown lines; tools/results.py says which commands made
the files."""

from __future__ import annotations

import json
import statistics
from collections.abc import Callable, Iterable
from pathlib import Path


def cell(value: object, digits: int = 3) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.{digits}g}" if abs(value) < 1e4 else f"{value:.0f}"
    return str(value)


def rows(header: list[str], body: list[list[object]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in body]
    return lines


def span(values: Iterable[float | None], digits: int = 3) -> str:
    """`a to b` over the values that are there, `-` when none is."""
    found = [v for v in values if v is not None]
    if not found:
        return "-"
    low, high = min(found), max(found)
    return cell(low, digits) if low == high else f"{cell(low, digits)} to {cell(high, digits)}"


def read(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


# First moves ---------------------------------------------------------------------------------

FIRST_MOVES = ("overhand", "sidehand")


def _first_move(doc: dict) -> list[object]:
    trials = doc["trials"]
    current = [t for t in trials if t["role"] == "current"]
    caught = [t for t in trials if t["caught"]]
    speeds = [(v, j) for t in trials for j, v in t["peak_joint_speed"].items()]
    peak, joint = max(speeds)
    last = trials[-1]
    return [doc["learner"], trials[0]["closest_approach"] * 1000, doc["success"], doc["steps"],
            doc["n_trials"], " -> ".join(cell(t["cost"]) for t in current),
            " -> ".join(f"{t['closest_approach'] * 1000:.1f}" for t in current),
            doc["rail_events"], f"{last['bar_to_bar']:.3f}", last["approach_speed"],
            f"{len(caught)} of {len(trials)}", span(t["catch_work"] for t in caught),
            span(t["catch_peak_force"] for t in caught), f"{peak:.2f} ({joint})",
            ", ".join(f"{k} {v:.3f}" for k, v in doc["coefficients"].items())]


def first_moves(runs: Path) -> list[str]:
    labels = ["learner", "untuned trial: closest approach (mm)", "learned", "steps", "trials",
              "cost at each step's current point",
              "closest approach at each step's current point (mm)", "rail events",
              "bar to bar of the learned trial (s)", "its speed at the closest approach (m/s)",
              "trials caught", "catch work of the caught trials (J)",
              "their peak wrist force (N)", "peak joint speed over the trials (rad/s)",
              "learned coefficients"]
    columns = [_first_move(read(runs / name / "result.json")) for name in FIRST_MOVES]
    return rows(["", *FIRST_MOVES], [[label, *(c[i] for c in columns)]
                                     for i, label in enumerate(labels)])


# Moves along a ladder ------------------------------------------------------------------------

def _retried(moves: list[dict]) -> str:
    again = [f"move {m['move']} ({m['n_trials']} trials, {m['attempts']} attempts)"
             for m in moves if m["attempts"] > 1]
    return ", ".join(again) or "none"


def _learning_row(label: str, folder: Path) -> list[object]:
    doc = read(folder / "result.json")
    moves = doc.get("moves") or []
    trials = [m["n_trials"] for m in moves]
    replay = read(folder / "replay" / "replay.json")
    return [label, doc["n_trials"], len(moves),
            sum(m["success"] for m in moves), sum(bool(m["within_tolerance"]) for m in moves),
            statistics.median(trials) if trials else None, sum(trials), _retried(moves),
            sum(m["rail_events"] for m in moves),
            f"{replay['moves_completed']} of {len(replay['moves'])}", replay["fell"],
            replay.get("mean_speed_y")]


def learning(runs: Path, folders: dict[str, str]) -> list[str]:
    return rows(["run", "move 0: trials", "later moves", "caught and held",
                 "learned (every index in tolerance)", "trials a later move (median)",
                 "trials of the later moves", "moves learned again", "rail events",
                 "replay: moves caught", "fell", "mean speed (m/s)"],
                [_learning_row(label, runs / name) for name, label in folders.items()])


def _pace_row(label: str, replay: dict) -> list[object]:
    later = replay["moves"][1:]
    pace = replay["pace"]
    periodic, total, c2c = pace["periodic"], pace["total"], pace["catch_to_catch"]
    peak = pace.get("peak_speed_ratio") or {}
    return [label, f"{replay['moves_completed']} of {len(replay['moves'])}",
            f"{c2c['median']:.2f} ({c2c['min']:.2f}-{c2c['max']:.2f})", periodic["speed"],
            periodic["positive_work"] / periodic["moves"], periodic["cost_of_transport"],
            f"{total['time']:.1f} s, {total['distance']:.2f} m, {total['speed']:.3f} m/s, "
            f"{total['cost_of_transport']:.2f}",
            span(m["catch_work"] for m in later), span(m["catch_peak_force"] for m in later),
            f"{peak['ratio']:.2f} ({peak['joint']})" if peak else None]


def pace(runs: Path, folders: dict[str, str]) -> list[str]:
    return rows(["run", "replay: moves caught", "catch to catch (s): median (min-max)",
                 "speed along the ladder (m/s)", "positive work a later move (J)",
                 "cost of transport (J/(kg m))",
                 "from rest: time, distance, speed, cost of transport",
                 "catch work (J)", "peak wrist force (N)", "peak joint speed / no-load"],
                [_pace_row(label, read(runs / name / "replay" / "replay.json"))
                 for name, label in folders.items()])


def ladders(folders: dict[str, str], other_ladders: dict[str, str] | None = None
            ) -> Callable[[Path], list[str]]:
    """The learning table and the pace table of these run folders (folder: row label); the
    later-move figures (pace, catch work and force) are over the replay's later moves."""

    def table(runs: Path) -> list[str]:
        lines = learning(runs, folders) + ["", "Pace and energy of the replays, over the later "
                                           "moves (catch to catch) unless said:", ""]
        lines += pace(runs, folders)
        for path, label in (other_ladders or {}).items():
            replay = read(runs / path)
            lines += ["", f"{label}: {replay['moves_completed']} consecutive catches from "
                      f"rest, then the replay stopped: {replay['stop_reason']}."]
        return lines

    return table


# Learners compared, robustness ---------------------------------------------------------------

def _over(value: object, budget: int) -> object:
    return f"> {budget}" if value is None else value


def compare(runs: Path) -> list[str]:
    return compare_table(read(runs / "compare" / "compare.json"))


def compare_table(doc: dict) -> list[str]:
    """`brachi compare`'s table, from its compare.json."""
    budget = doc["budget"]
    body = []
    for entry in doc["learners"].values():
        own = entry["estimate"]
        body.append([entry["learner"], entry["noise"], f"{entry['success_rate']:.0%}",
                     _over(entry["median_trials"], budget), _over(entry["worst_trials"], budget),
                     _over(entry["trials_to_tolerance"], budget), f"{own['success_rate']:.0%}",
                     _over(own["median_trials"], budget), _over(own["worst_trials"], budget),
                     entry["median_misses_after_first_catch"], entry["median_wall_s"]])
    return [f"{len(doc['seeds'])} seeds, tracker noise {doc['tracker_noise_on'] * 1000:g} mm, "
            f"budget {budget} trials:", ""] + rows(
        ["learner", "noise", "success", "median trials", "worst trials",
         "median trials to tolerance", "own success", "own median", "own worst",
         "misses after the first catch", "median wall s"], body)


def _entry(doc: dict, learner: str) -> str:
    entry = doc["learners"].get(learner)
    if entry is None:
        return "-"
    trials = _over(entry["trials_to_tolerance"], doc["budget"])
    return f"{entry['success_rate']:.0%}, {cell(trials)}"


def tasks(variants: dict[str, str], learners: tuple[str, ...]) -> Callable[[Path], list[str]]:
    """A row per task (folder: label) of `brachi compare` runs, a column per learner: the
    success rate and the median trials to a held catch with every index in tolerance."""

    def table(runs: Path) -> list[str]:
        docs = {label: read(runs / name / "compare.json") for name, label in variants.items()}
        first, doc = next(iter(docs.items()))
        return [f"On {first}:", "", *compare_table(doc), "", "On each task:", "", *rows(
            ["task", *(f"`{n}`" for n in learners)],
            [[label, *(_entry(doc, n) for n in learners)] for label, doc in docs.items()])]

    return table


def _cells(doc: dict, learner: str, **fixed: float) -> list[dict]:
    return [c for c in doc["cells"] if c["learner"] == learner
            and all(c["overrides"][k.replace("_", ".", 1)] == v for k, v in fixed.items())]


def _the_set(doc: dict, learner: str) -> list[tuple[str, dict]]:
    """Issue 13's robustness set: the spacings and masses without noise (a noise-free cell
    once: its repeats are the same run), the default task with 2 mm noise on every repeat."""
    spacings = [s for s in doc["axes"]["ladder.spacing"] if s != 0.40]
    masses = [m for m in doc["axes"]["robot.mass_scale"] if m != 1.0]
    found = [(f"spacing {s} m", _cells(doc, learner, ladder_spacing=s, robot_mass_scale=1.0,
                                     tracker_noise=0.0)[0]) for s in spacings]
    found += [(f"mass x{m}", _cells(doc, learner, ladder_spacing=0.40, robot_mass_scale=m,
                                    tracker_noise=0.0)[0]) for m in masses]
    found += [(f"noise, repeat {i}", c) for i, c in enumerate(_cells(
        doc, learner, ladder_spacing=0.40, robot_mass_scale=1.0, tracker_noise=0.002))]
    return found


def robustness(runs: Path) -> list[str]:
    doc = read(runs / "robustness" / "sweep.json")
    body = []
    for learner in doc["learners"]:
        cells = _the_set(doc, learner)
        grid = [c for c in doc["cells"] if c["learner"] == learner]
        wins = [c for c in grid if c["success"]]
        fails = [c for c in grid if not c["success"]]
        where = {s: sum(c["overrides"]["ladder.spacing"] == s for c in fails)
                 for s in doc["axes"]["ladder.spacing"]}
        body.append([f"`{learner}`", f"{sum(c['success'] for _, c in cells)} of {len(cells)}",
                     "; ".join(f"{name}: {c['trials'] if c['success'] else 'fails'}"
                               for name, c in cells),
                     f"{len(wins)} of {len(grid)}",
                     statistics.median(c["trials"] for c in wins) if wins else None,
                     sum(c["trials"] == 25 for c in wins),
                     ", ".join(f"{s} m: {n}" for s, n in where.items() if n) or "none",
                     sum(c["overrides"]["tracker.noise"] > 0 for c in fails)])
    return rows(["learner", "the set", "its cells: trials to success", "the grid",
                 "median trials (successes)", "successes at trial 25",
                 "the grid's failures, by spacing", "of them with noise"], body) + [
        "", "The success map (`success_map.png`): a row per learner, each cell's success rate "
        "and median trials to success.", "",
        "![success map of the over-hand robustness sweep](overhand-robustness-success-map.png)"]


# Speed ---------------------------------------------------------------------------------------

SPEED = [("engine_ratio", "a trial (C engine) against a bare `mj_step` loop, the lower of the "
          "untuned and the learned trial"),
         ("engines.untuned.ratio", "the untuned trial (a miss)"),
         ("engines.learned.ratio", "the learned trial (a catch)"),
         ("engines.learned.rollout_ratio", "the learned trial's rollout calls alone"),
         ("engines.learned.python_ratio", "the learned trial on the Python loop engine"),
         ("gym_ratio", "the Gymnasium environment at 50 Hz against the bare loop, lowest case"),
         ("threads_speedup", "a learning step's 6 trials on the threads against one"),
         ("threads_speedup_reusing", "the same, each trial from the last release"),
         ("bare_threads_speedup", "bare rollouts on the threads against one: the ceiling"),
         ("threads_cpu_ratio", "CPU time of the step's trials, threads over one thread"),
         ("bare_threads_cpu_ratio", "the same for the bare rollouts"),
         ("learn_default_s", "`brachi learn scenarios/overhand.yaml --no-report`, s wall"),
         ("learn.default.learn_s", "its learning alone (result.json `wall_time`), s"),
         ("learn_workers1_s", "the same command with `--workers 1`, s wall"),
         ("learn.workers1.learn_s", "its learning alone, s")]


def _key(doc: dict, dotted: str) -> object:
    for part in dotted.split("."):
        doc = doc.get(part) if isinstance(doc, dict) else None
    return doc


def speed(runs: Path) -> list[str]:
    doc = read(runs / "bench.json")
    body = [[f"`{key}`", what, _key(doc, key)] for key, what in SPEED
            if _key(doc, key) is not None]
    load = doc.get("load_average")
    lines = rows(["figure", "what", "value"], body)
    return lines + ([] if not load else
                    ["", f"Load average at the benchmark's end: {load[0]:.2f}."])
