"""Deep RL against brachi's learners, counted in episodes: `python benchmarks/rl.py`.

Trains PPO (set-point and residual actions) and SAC (residual actions) of Stable-Baselines3
(``pip install -e '.[rl]'``) on ``brachi/Overhand-v0`` at 50 Hz with 2 mm tracker noise (the
noise of ``brachi compare --noise on``), `--seeds` seeds each, to each of `--budgets`
episodes in turn (every run to the first budget, then to the next, ...), and then, in a last
phase, each run for an equal share of what is left of `--hours` of wall time on `--workers`
processes (budget "max": as many episodes as that allows). After each budget the run's
deterministic policy is evaluated on `--eval-episodes` episodes, each with its own tracker
noise. `--json FILE` gets, per algorithm, action mode, seed and budget: the policy's success
rate (a held catch with every index within tolerance) and held-catch rate, the first training
episode with a held catch and with a success, environment steps and wall time; rewritten
after every finished task. Runs are checkpointed (`benchmarks/rl_train.py`) in `--out`: kill
the script, run the same command again, and it goes on.

    python benchmarks/rl.py --json docs/rl.json --out runs/rl-study     # the study (2 h)
    python benchmarks/rl.py --smoke                                      # < 1 min
    python benchmarks/rl.py --report docs/rl.json --compare runs/compare-rl/compare.json \\
        --figure docs/rl.png                     # the table (markdown) and the figure
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

import rl_train
from rl_train import RUNS, Settings, run_name

BUDGETS = (10, 100, 1000)
COST = {"sac": 10.0, "ppo": 1.0}  # rough cost of an episode: the longest tasks go first


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", type=Path, metavar="FILE", help="write the figures here")
    p.add_argument("--out", type=Path, help="the runs' folder (kept for resuming; default "
                   "runs/rl-study, or a temporary folder with --smoke)")
    p.add_argument("--hours", type=float, default=2.0,
                   help="wall time of the whole study, the last phase's share included")
    p.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                   help="runs trained at once, each on one core (1: in this process)")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--budgets", type=lambda s: [int(b) for b in s.split(",")],
                   default=list(BUDGETS), help="episodes, comma-separated (default 10,100,1000)")
    p.add_argument("--runs", type=lambda s: [tuple(r.split("/")) for r in s.split(",")],
                   default=list(RUNS), help="ALGORITHM/MODE, comma-separated (default "
                   "ppo/setpoints,ppo/residual,sac/residual)")
    p.add_argument("--eval-episodes", type=int, default=10)
    p.add_argument("--checkpoint-minutes", type=float, default=10.0)
    p.add_argument("--sac-net", type=lambda s: tuple(int(n) for n in s.split(",")),
                   default=rl_train.SAC_NET, help="SAC's hidden layers (default 64,64; "
                   "Stable-Baselines3's own: 256,256)")
    p.add_argument("--smoke", action="store_true", help="a tiny study: 1 seed, budgets 1 "
                   "and 2, a last phase of about 2 s a run, 1 evaluation episode")
    p.add_argument("--report", type=Path, metavar="RL_JSON",
                   help="no training: the table and figure of a study's JSON")
    p.add_argument("--compare", type=Path, action="append", default=[], metavar="JSON",
                   help="with --report: a `brachi compare` compare.json to set beside it")
    p.add_argument("--figure", type=Path, help="with --report: where the figure goes")
    args = p.parse_args(argv)
    if args.smoke:
        args.seeds, args.budgets, args.eval_episodes, args.workers = 1, [1, 2], 1, 1
        args.hours = None  # the last phase: SMOKE_SHARE s a run
    for name in ("seeds", "workers", "eval_episodes"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    if args.budgets != sorted(set(args.budgets)) or min(args.budgets) < 1:
        p.error("--budgets must be increasing whole numbers of episodes, at least 1")
    bad = [r for r in args.runs if r not in RUNS]
    if bad:
        p.error(f"--runs: unknown {bad}; known: {', '.join('/'.join(r) for r in RUNS)}")
    return args


SMOKE_SHARE = 2.0  # s of training a run in the smoke's last phase


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.report:
        import rl_report

        print(rl_report.report(args.report, args.compare, args.figure))
        return 0
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401
    except ImportError as exc:
        print(f"benchmarks/rl.py needs the RL extra: pip install -e '.[rl]' ({exc})",
              file=sys.stderr)
        return 3
    if args.out is None:
        args.out = (Path(tempfile.mkdtemp(prefix="brachi-rl-smoke-")) if args.smoke
                    else Path("runs/rl-study"))
    return study(args)


def study(args: argparse.Namespace) -> int:
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    config = {"runs": ["/".join(r) for r in args.runs], "seeds": args.seeds,
              "budgets": args.budgets, "hours": args.hours, "workers": args.workers,
              "eval_episodes": args.eval_episodes, "smoke": args.smoke,
              "sac_net": list(args.sac_net)}
    path = out / "study.json"
    saved = json.loads(path.read_text()) if path.exists() else None
    if saved is not None and saved["config"] != config:
        print(f"{out} holds a study with other settings ({saved['config']}): give another "
              f"--out, or the same settings to go on with it", file=sys.stderr)
        return 2
    doc = saved or {"config": config, "wall_s": 0.0, "max_share_s": None,
                    "command": " ".join(["python", *sys.argv])}
    settings = Settings(out=out, eval_episodes=args.eval_episodes, smoke=args.smoke,
                        checkpoint_s=args.checkpoint_minutes * 60, sac_net=args.sac_net)
    started, before = time.monotonic(), doc["wall_s"]
    runs = [(a, m, s) for a, m in args.runs for s in range(args.seeds)]

    def tick() -> None:
        doc["wall_s"] = before + time.monotonic() - started
        rl_train.write_json(path, doc)
        if args.json:
            rl_train.write_json(args.json, collect(out, runs, doc))

    tick()
    for budget in [*args.budgets, "max"]:
        share = None
        if budget == "max":
            if doc["max_share_s"] is None:  # once, at the phase's start: kept for a resume
                rounds = math.ceil(len(runs) / args.workers)
                left = (SMOKE_SHARE * rounds if args.smoke
                        else args.hours * 3600 - doc["wall_s"])
                doc["max_share_s"] = max(0.0, left) / rounds
                tick()
            share = doc["max_share_s"]
            if share <= 0:
                print("budget max: no time left (--hours), no last phase", flush=True)
                continue
        todo = [r for r in runs if not rl_train.done(
            rl_train.read_state(out / run_name(*r)), budget)]
        todo.sort(key=lambda r: -COST[r[0]])
        print(f"budget {budget}: {len(todo)} runs to train"
              + (f", {share:.0f} s each" if share is not None else ""), flush=True)
        for state in tasks(todo, budget, settings, share, args.workers):
            print(line(state), flush=True)
            tick()
    tick()
    print(f"done in {doc['wall_s'] / 60:.1f} min of wall time (all sessions); runs in {out}"
          + (f"; figures in {args.json}" if args.json else ""))
    return 0


def tasks(todo: list[tuple], budget, settings: Settings, share, workers: int):
    """Each run of `todo` trained to `budget` and evaluated: its state, as each finishes."""
    if workers == 1:
        for algorithm, mode, seed in todo:
            yield rl_train.train(algorithm, mode, seed, budget, settings, share)
        return
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(rl_train.train, a, m, s, budget, settings, share)
                   for a, m, s in todo]
        for future in as_completed(futures):
            yield future.result()


def line(state: dict) -> str:
    e = state["evaluations"][-1]
    first = state["first_success_episode"] or "-"
    held = state["first_held_episode"] or "-"
    return (f"  {state['algorithm']}/{state['mode']} seed {state['seed']} at {e['budget']}: "
            f"{e['episodes']} episodes, {e['env_steps']} steps, {e['train_wall_s']:.0f} s; "
            f"policy: success {e['success_rate']:.0%}, held {e['held_rate']:.0%}, closest "
            f"{_mm(e['closest_approach_median'])}; first held catch {held}, first success "
            f"{first}")


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{value * 1000:.0f} mm"


def collect(out: Path, runs: list[tuple], doc: dict) -> dict:
    """The study's JSON: its settings and wall time, and every run's state."""
    states = [rl_train.read_state(out / run_name(*r)) for r in runs]
    return {"study": {**doc["config"], "wall_s": doc["wall_s"],
                      "max_share_s": doc["max_share_s"], "command": doc["command"],
                      "scenario": "overhand", "control_hz": rl_train.CONTROL_HZ,
                      "tracker_noise": rl_train.NOISE, "versions": versions()},
            "runs": [s for s in states if s is not None]}


def versions() -> dict:
    from importlib.metadata import version

    return {name: version(name) for name in
            ("brachi", "mujoco", "stable-baselines3", "torch", "gymnasium")}


if __name__ == "__main__":
    sys.exit(main())
