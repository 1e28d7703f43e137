"""Before/after identity check for refactors: every result file of the shipped scenarios.

    python tools/same_results.py manifest OUT.json   # learn + report + replay, hash each file
    python tools/same_results.py compare A.json B.json
    python tools/same_results.py manifest OUT.json --drop KEY,KEY  # JSON hashed without KEYs

`manifest` runs `brachi learn` (with its report) on each shipped scenario, and `brachi replay`
on the continuous ones, in a temporary folder, and writes one sha256 per file. JSON files are
hashed without the fields that differ run to run (wall times, dates, paths, versions); every
other byte counts. `compare` prints each file that differs and exits 1 if any does. `--drop`
leaves the named keys out of every JSON file (at any depth) before hashing: a change that only
adds fields is checked against a manifest made with the same `--drop` before it (the pages
that show the new fields still differ).
"""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ["overhand", "sidehand", "continuous", "sidehand_continuous"]
CONTINUOUS = {"continuous", "sidehand_continuous"}
VOLATILE = {"wall_time", "trial_wall", "meta", "created", "run_dir", "out", "path",
            "scenario_file", "behaviour_file", "duration_s", "elapsed"}

PAGE_VOLATILE = (rb"/tmp/[^\s\"<]*", rb"\d{4}-\d\d-\d\d[T ][\d:.+]+", rb"[\d.]+ s wall",
                 rb"wall time [\d.]+ s", rb"(?<=wall time of learning)(</th><td>| \| )[\d.]+ s",
                 rb"(?<=git revision)(</th><td>| \| )[^<|]*",
                 rb"(?<=uncommitted changes)(</th><td>| \| )[^<|]*")


def _scrub(value: object, drop: frozenset[str] = frozenset()) -> object:
    if isinstance(value, dict):
        return {k: _scrub(v, drop) for k, v in value.items()
                if k not in VOLATILE and k not in drop}
    if isinstance(value, list):
        return [_scrub(v, drop) for v in value]
    return value


def _digest(path: Path, drop: frozenset[str] = frozenset()) -> str:
    data = path.read_bytes()
    if path.suffix in (".json", ".jsonl"):
        lines = data.decode().splitlines() if path.suffix == ".jsonl" else [data.decode()]
        data = "\n".join(json.dumps(_scrub(json.loads(x), drop), sort_keys=True)
                         for x in lines if x.strip()).encode()
    if path.suffix in (".html", ".md"):  # the page names its run folder, date, wall times
        for pattern in PAGE_VOLATILE:  # and the git revision it was made at
            data = re.sub(pattern, b"", data)
    return hashlib.sha256(data).hexdigest()


def manifest(out: Path, drop: frozenset[str] = frozenset()) -> None:
    hashes: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENARIOS:
            run = Path(tmp) / name
            cmd = [sys.executable, "-m", "brachi", "learn",
                   str(ROOT / "scenarios" / f"{name}.yaml"), "--out", str(run)]
            subprocess.run(cmd, check=False, capture_output=True, cwd=ROOT)
            if name in CONTINUOUS:
                subprocess.run([sys.executable, "-m", "brachi", "replay", str(run), "--no-video"],
                               check=False, capture_output=True, cwd=ROOT)
            for path in sorted(p for p in run.rglob("*") if p.is_file()):
                hashes[f"{name}/{path.relative_to(run)}"] = _digest(path, drop)
    out.write_text(json.dumps(hashes, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"{len(hashes)} files -> {out}")


def compare(a: Path, b: Path) -> int:
    ha, hb = (json.loads(p.read_text()) for p in (a, b))
    differ = sorted(k for k in ha.keys() | hb.keys() if ha.get(k) != hb.get(k))
    for key in differ:
        print(f"differs: {key}" if key in ha and key in hb else f"only in one: {key}")
    print(f"{len(ha.keys() | hb.keys())} files, {len(differ)} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["manifest"]:
        dropped = sys.argv[4].split(",") if sys.argv[3:4] == ["--drop"] else []
        manifest(Path(sys.argv[2]), frozenset(dropped))
    elif sys.argv[1:2] == ["compare"]:
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3])))
    else:
        sys.exit(__doc__)
