"""Design target motions over the envelope of gaps and rises; write a scenario's `targets:`.

    python tools/design_targets.py design SCENARIO --reference r4=1.0526,... --out REC.json
    python tools/design_targets.py yaml REC.json            # the `targets:` block to paste
    python tools/design_targets.py check REC.json --at 0.42,0.02 --at 0.34,-0.04 ...

The paper designs each primitive "based on a target motion" and takes the targets p* from it.
brachi's shipped targets were the indices of one target motion, designed for a 0.40 m level
gap; on another gap they ask for a motion that belongs to another geometry. `design` designs
one target motion per node of a grid of (gap, rise), each on a two-bar ladder (bar 0 at the
scenario's height, bar 1 `gap` along and `rise` up), from the scenario's first-move settings:

- the motion is the scenario's behaviour tree with its learned coefficients (the scenario's
  `learning.coefficients`, or `--coefficients`) set; every other coefficient as the scenario
  has it. Only coefficients the learner learns are designed, so the learner can reach every
  target motion exactly;
- at the design geometry (the scenario's own first move) it is the reference motion
  (`--reference`: the undistorted target motion of the shipped primitives, or `solve`: the
  coefficients that meet the scenario's targets there, found by least squares);
- at every other node it is the least change from the reference (in the coefficients) that
  catches the bar at the depth index's target (the bar that far from the jaw's centre,
  within `--depth-tolerance`), holds it, and catches gently: the hand at most `--max-speed`
  m/s at the catch, the grip axis within `--max-misalignment` rad of the bar's, the wrist
  force at most `--max-force` N. Found by least squares on those residuals (scipy, bounded,
  finite differences), by continuation: from the nearest node already designed, then from
  the reference when that start does not lead to such a catch.

The record (JSON) has each node's coefficients, indices, approach speed, misalignment and
peak wrist force. `yaml` writes the `targets:` block: per index (all but the depth index,
whose target is the jaw's depth everywhere) the change of the designed motion's index from the
reference motion's, so 0 at the design geometry, where the scenario's targets stay as they
are. `check` designs motions at geometries between the nodes and prints how far their indices
are from the targets the tables give there (bilinear), in tolerances: how well the tables
stand for the designed motions between nodes.

Runs on one core; a 5 x 5 grid takes a few minutes. Deterministic: no random numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from target_motion import Designer, LaterDesigner, parse_values, show

from brachi.config.models import TargetsSpec
from brachi.measure.targets import change_at, geometry

GAPS = (0.30, 0.35, 0.40, 0.45, 0.50)
RISES = (-0.08, -0.04, 0.0, 0.04, 0.08)


def design(args) -> None:
    settings = {"depth_index": args.depth_index, "depth_tolerance": args.depth_tolerance,
                "max_speed": args.max_speed, "max_misalignment": args.max_misalignment,
                "max_force": args.max_force, "max_nfev": args.max_nfev,
                "keep": parse_values(args.keep), "smooth": args.smooth,
                "posture": args.posture}
    names = args.coefficients.split(",") if args.coefficients else None
    if args.later:
        first = parse_values(args.first)
        d = LaterDesigner(args.scenario, args.set or [], names, settings, first, args.first_gap)
        home = (args.first_gap, 0.0)
    else:
        d = Designer(args.scenario, args.set or [], names, settings)
        home = geometry(d.scenario.ladder, d.scenario.ladder.start, d.scenario.ladder.target)
    sc = d.scenario
    gaps = [float(v) for v in args.gaps.split(",")]
    rises = [float(v) for v in args.rises.split(",")]
    nodes = [(g, r) for g in gaps for r in rises]
    if not any(abs(g - home[0]) < 1e-9 and abs(r - home[1]) < 1e-9 for g, r in nodes):
        sys.exit(f"the nodes must include the design geometry {home}")
    step_g = (gaps[-1] - gaps[0]) / max(1, len(gaps) - 1) or 1.0
    step_r = (rises[-1] - rises[0]) / max(1, len(rises) - 1) or 1.0

    def far(a, b):
        return abs(a[0] - b[0]) / step_g + abs(a[1] - b[1]) / step_r

    t0 = time.time()
    ref = d.reference(args.reference)
    _, ref_res = d.residuals(ref, ref, *home)
    d.posture_base = dict(ref_res.performance)
    done: dict[tuple[float, float], dict] = {}
    if args.resume:  # the nodes a record designed, designed on from there
        for n in json.loads(Path(args.resume).read_text())["nodes"]:
            if (n["gap"], n["rise"]) in nodes:
                done[(n["gap"], n["rise"])] = n
    for g, r in sorted(nodes, key=lambda n: (far(n, home), n[1], n[0])):
        if (g, r) in done:
            continue
        if far((g, r), home) < 1e-9:
            done[(g, r)] = d.node(ref, ref_res, g, r, "reference", 1)
        else:
            near = min(done, key=lambda n: (far(n, (g, r)), far(n, home)))
            tries = [(f"node {near[0]:g},{near[1]:g}",
                      np.array(list(done[near]["coefficients"].values())))]
            tries.append(("reference", ref))
            best = None
            for label, x0 in tries:
                fit, res = d.solve(x0, ref, g, r)
                node = d.node(fit.x, res, g, r, label, int(fit.nfev))
                node["objective"] = float(fit.cost)
                if best is None or (node["feasible"], -node["objective"]) > (
                        best["feasible"], -best["objective"]):
                    best = node
                if node["feasible"]:
                    break
            done[(g, r)] = best
        show(done[(g, r)], d.depth_index)
    def coefficients(n):
        return np.array(list(done[n]["coefficients"].values()))

    for sweep in range(args.sweeps):  # each node again from its neighbours' motions
        better = 0
        for g, r in sorted(nodes, key=lambda n: (far(n, home), n[1], n[0])):
            here = done[(g, r)]
            if far((g, r), home) < 1e-9:
                continue
            around = sorted(n for n in done if abs(far(n, (g, r)) - 1) < 1e-9)
            # the least change from the reference, and (--smooth mu) from the neighbours:
            # |c - ref|^2 + mu sum |c - c_m|^2 = (1 + k mu) |c - aim|^2 + const
            mu = args.smooth
            aim = (ref + mu * sum(coefficients(n) for n in around)) / (1 + mu * len(around))
            weight = math.sqrt(1 + mu * len(around))
            if mu:
                vec, _ = d.residuals(coefficients((g, r)), aim, g, r, weight)
                here = {**here, "objective": 0.5 * float(vec @ vec)}
            for label, x0 in [("itself", coefficients((g, r))),
                              *((f"node {n[0]:g},{n[1]:g}", coefficients(n)) for n in around)]:
                if label == "itself" and not mu:
                    continue
                fit, res = d.solve(x0, aim, g, r, weight)
                node = d.node(fit.x, res, g, r, f"{label} (sweep {sweep + 1})", int(fit.nfev))
                node["objective"] = float(fit.cost)
                if node["feasible"] and (not here["feasible"]
                                         or node["objective"] < here["objective"] - 1e-4):
                    here = node
                    better += 1
            done[(g, r)] = here
            show(here, d.depth_index)
        print(f"sweep {sweep + 1}: {better} nodes with less change", flush=True)
        if not better:
            break
    for g, r in sorted(nodes, key=lambda n: (far(n, home), n[1], n[0])):
        here = done[(g, r)]
        if here["feasible"] or far((g, r), home) < 1e-9 or not args.cma:
            continue
        near = min((n for n in done if done[n]["feasible"]), default=None,
                   key=lambda n: (far(n, (g, r)), far(n, home)))
        x0 = np.array(list(done[near or home]["coefficients"].values()))
        node = d.global_search(x0, ref, g, r, args.cma)
        if node["feasible"] or node["objective"] < here.get("objective", math.inf):
            done[(g, r)] = node
        show(done[(g, r)], d.depth_index)
    record = {
        "scenario": str(args.scenario), "overrides": args.set or [], "settings": settings,
        "later": bool(args.later), "first": parse_values(args.first or ""),
        "first_gap": args.first_gap,
        "coefficients": d.names, "design_geometry": list(home),
        "reference": dict(zip(d.names, map(float, ref), strict=True)),
        "reference_indices": dict(ref_res.performance),
        "targets": {n: float(i.target) for n, i in sc.indices.items()},
        "gaps": gaps, "rises": rises,
        "nodes": [done[n] for n in nodes], "trials": d.trials,
        "wall_s": round(time.time() - t0, 1)}
    Path(args.out).write_text(json.dumps(record, indent=1) + "\n")
    bad = [n for n in record["nodes"] if not n["feasible"]]
    print(f"{len(nodes) - len(bad)} of {len(nodes)} nodes designed, {d.trials} trials, "
          f"{record['wall_s']} s -> {args.out}")


def tables(record: dict, digits: int = 4) -> TargetsSpec:
    """The targets spec of a design record: each index's change from the reference motion's
    index at every node (none for the depth index)."""
    gaps, rises = record["gaps"], record["rises"]
    at = {(n["gap"], n["rise"]): n for n in record["nodes"]}
    base = record["reference_indices"]
    fixed = {record["settings"]["depth_index"], *record["settings"].get("keep", {})}
    change = {name: [[round(at[(g, r)]["indices"][name] - base[name], digits) + 0.0
                      for r in rises] for g in gaps]
              for name in base if name not in fixed}
    return TargetsSpec(gaps=gaps, rises=rises, change=change)


def to_yaml(record: dict, key: str = "targets", indent: int = 0) -> str:
    spec = tables(record)
    lines = [f"{key}:",
             f"  gaps: [{', '.join(f'{g:.2f}' for g in spec.gaps)}]"
             "          # m: a row of each table per gap",
             f"  rises: [{', '.join(f'{r:.2f}' for r in spec.rises)}]"
             "   # m: a value in each row per rise",
             "  change:                 # p* - target (m or rad, as the index)"]
    for name, rows in spec.change.items():
        lines.append(f"    {name}:")
        for g, row in zip(spec.gaps, rows, strict=True):
            lines.append(f"      - [{', '.join(f'{v:7.4f}' for v in row)}]   # gap {g:.2f}")
    return "".join(" " * indent + line + "\n" for line in lines)


def check(args) -> None:
    record = json.loads(Path(args.record).read_text())
    settings = {**record["settings"], "max_nfev": args.max_nfev}
    if record.get("later"):
        d = LaterDesigner(args.scenario or record["scenario"], record["overrides"],
                          record["coefficients"], settings, record["first"],
                          record["first_gap"])
    else:
        d = Designer(args.scenario or record["scenario"], record["overrides"],
                     record["coefficients"], settings)
    d.posture_base = dict(record["reference_indices"])
    spec = tables(record)
    ref = np.array(list(record["reference"].values()))
    tol = {n: i.tolerance for n, i in d.scenario.indices.items()}
    nodes = {(n["gap"], n["rise"]): n for n in record["nodes"]}
    worst: dict[str, float] = {}
    for text in args.at:
        g, r = (float(v) for v in text.split(","))
        near = min(nodes, key=lambda n: abs(n[0] - g) / 0.05 + abs(n[1] - r) / 0.04)
        x0 = np.array(list(nodes[near]["coefficients"].values()))
        fit, res = d.solve(x0, ref, g, r)
        if not d.feasible(res):
            fit, res = d.solve(ref, ref, g, r)
        row = {}
        for name, value in res.performance.items():
            want = record["targets"][name] + change_at(spec, name, g, r)
            if name not in spec.change:
                want = record["targets"][name]
            row[name] = (value - want) / tol[name]
            worst[name] = max(worst.get(name, 0.0), abs(row[name]))
        print(f"{g:.3f} {r:+.3f} {'ok ' if d.feasible(res) else 'BAD'} "
              + " ".join(f"{k}={v:+.2f}" for k, v in row.items()), flush=True)
    print("largest |designed - table| in tolerances:",
          " ".join(f"{k}={v:.2f}" for k, v in worst.items()))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    a = sub.add_parser("design", help="design a target motion at every node")
    a.add_argument("scenario")
    a.add_argument("--set", action="append", help="KEY=VALUE, as brachi learn --set")
    a.add_argument("--reference", required=True,
                   help="NAME=VALUE,... of the reference motion (others as the scenario), "
                        "or 'solve'")
    a.add_argument("--coefficients", help="the designed coefficients (default: learned)")
    a.add_argument("--gaps", default=",".join(map(str, GAPS)))
    a.add_argument("--rises", default=",".join(map(str, RISES)))
    a.add_argument("--depth-index", default="d_hand")
    a.add_argument("--depth-tolerance", type=float, default=0.001)
    a.add_argument("--max-speed", type=float, default=0.30)
    a.add_argument("--max-misalignment", type=float, default=0.40)
    a.add_argument("--max-force", type=float, default=400.0)
    a.add_argument("--max-nfev", type=int, default=150)
    a.add_argument("--sweeps", type=int, default=2,
                   help="passes that design each node again from its neighbours' motions, "
                        "keeping the least change (stops early when none is less)")
    a.add_argument("--smooth", type=float, default=0.0,
                   help="mu: the sweeps' least change counts mu times the change from each "
                        "neighbouring node's motion beside the change from the reference")
    a.add_argument("--posture", type=float, default=0.0,
                   help="kappa: the least change also counts kappa times each index's change "
                        "from the reference motion's (in tolerances): the same motion, as far "
                        "as the geometry allows")
    a.add_argument("--resume", help="a design record: its nodes are kept as the first pass")
    a.add_argument("--cma", type=int, default=700,
                   help="trials of a CMA-ES search at a node where least squares found no "
                        "gentle catch (0: none)")
    a.add_argument("--later", action="store_true",
                   help="design a later move (move 1, with the scenario's continuous: "
                        "coefficients and indices) after a first move --first-gap level")
    a.add_argument("--first", help="NAME=VALUE,...: the first move's coefficients (--later)")
    a.add_argument("--first-gap", type=float, default=0.40)
    a.add_argument("--keep", default="",
                   help="indices (comma-separated) held within this fraction of their "
                        "tolerance of the reference's target at every node: NAME=FRACTION")
    a.add_argument("--out", required=True)
    b = sub.add_parser("yaml", help="print the targets: block of a design record")
    b.add_argument("record")
    b.add_argument("--key", default="targets")
    b.add_argument("--indent", type=int, default=0, help="spaces before every line (2: "
                   "under continuous:)")
    c = sub.add_parser("check", help="design between the nodes; compare with the tables")
    c.add_argument("record")
    c.add_argument("--scenario")
    c.add_argument("--at", action="append", required=True, help="GAP,RISE")
    c.add_argument("--max-nfev", type=int, default=150)
    args = ap.parse_args(argv)
    if args.command == "design":
        design(args)
    elif args.command == "yaml":
        print(to_yaml(json.loads(Path(args.record).read_text()), args.key, args.indent), end="")
    else:
        check(args)


if __name__ == "__main__":
    main()
