"""The studies' wall time against another checkout of brachi, from one run of this script:

    python benchmarks/studies.py --against /tmp/brachi-old     # a clone at an older commit

runs `brachi compare scenarios/overhand.yaml --seeds 5` and `brachi sweep
scenarios/sweeps/overhand-robustness.yaml` as subprocesses with PYTHONPATH at this checkout
and at the other, in turn (`--rounds` times each), and prints each wall time, the speedups
(other / this, medians) and whether the two gave the same results (timings aside). `--json
FILE` writes the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIES = {
    "compare": ["compare", "scenarios/overhand.yaml", "--seeds", "5"],
    "sweep": ["sweep", "scenarios/sweeps/overhand-robustness.yaml"],
}
TIMINGS = {"wall_s", "total_wall_s", "wall_time", "trial_wall", "median_wall_s", "wall", "meta",
           "created", "started", "finished", "elapsed", "out", "path", "version"}


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def run(checkout: Path, args: list[str]) -> tuple[float, object]:
    """Wall s of `python -m brachi ARGS --out TMP` with brachi from `checkout`, and what it
    wrote (its JSON files, timings removed)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        env = {**os.environ, "PYTHONPATH": str(checkout)}
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "brachi", *args, "--out", str(out)],
                              cwd=checkout, env=env, capture_output=True, text=True,
                              check=False)
        wall = time.perf_counter() - t0
        if proc.returncode not in (0, 1):
            raise SystemExit(f"{checkout}: brachi {' '.join(args)} exited {proc.returncode}:\n"
                             f"{proc.stderr[-2000:]}")
        docs = {p.name: without_timings(json.loads(p.read_text()))
                for p in sorted(out.glob("*.json"))}
    return wall, docs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, required=True, help="the other checkout")
    parser.add_argument("--rounds", type=int, default=1, help="runs of each, in turn")
    parser.add_argument("--only", choices=sorted(STUDIES), help="one study only")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the figures here")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    figures = {}
    for name, study in STUDIES.items():
        if args.only and name != args.only:
            continue
        walls: dict[str, list[float]] = {"this": [], "other": []}
        same = True
        for _ in range(args.rounds):
            other_s, other_doc = run(args.against.resolve(), study)
            this_s, this_doc = run(ROOT, study)
            walls["other"].append(other_s)
            walls["this"].append(this_s)
            same = same and other_doc == this_doc
            print(f"  {name}: other {other_s:.1f} s, this {this_s:.1f} s", flush=True)
        this, other = statistics.median(walls["this"]), statistics.median(walls["other"])
        figures[name] = {"this_s": this, "other_s": other, "speedup": other / this,
                         "walls": walls, "same_results": same}
        print(f"brachi {' '.join(study)}: {other:.1f} s -> {this:.1f} s, "
              f"{other / this:.2f} x; results {'the same' if same else 'DIFFER'}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    if args.json:
        args.json.write_text(json.dumps({"against": str(args.against), **figures}, indent=2)
                             + "\n")


if __name__ == "__main__":
    main()
