"""How fast brachi runs, from one run of this script: `python benchmarks/bench.py`.

1. The trial engines against MuJoCo's own stepping on the same compiled model: a bare loop
   `data.ctrl[:] = u[i]; mj_step(model, data)` replays a trial's control sequence and grip
   events (the same physics: the final states are compared bit for bit), against
   `TrialRunner.run` whole (set-points, grip checks, markers, tracker and indices) with the
   C engine (`mujoco.rollout` in chunks, collision detection skipped where no contact can
   happen) and with the Python step loop, on the untuned trial (a miss) and the learned one
   (a catch). Beside the whole trial, the C engine's step loop alone (`ChunkStepper.run`:
   rollout, grip checks, records) and its rollout calls alone, each against the bare loop:
   how much of a trial's time is MuJoCo's; and the share of the engine's steps rolled out
   without collision detection.
2. The trials of a learning step (step 1 of over-hand: the current point and its 5 probes)
   on one trial runner against `--workers` runners (this thread and worker threads), each
   trial from the start (`threads_speedup`) and each from the last trial's release state
   (`threads_speedup_reusing`, as learning runs them); and the machine's own ceiling for
   that, the same number of bare rollouts (no Python between steps) on one thread against
   as many threads (`bare_threads_speedup`). Beside each, the CPU time of the same work on
   the threads over one thread's (`threads_cpu_ratio`, `bare_threads_cpu_ratio`): waiting
   for the GIL takes none, so a ratio above 1 is the cores running slower side by side.
3. `brachi learn scenarios/overhand.yaml --no-report` as a subprocess, wall time, with the
   default workers and with `--workers 1`.
4. The Gymnasium environment at 50 Hz (`benchmarks/gym_speed.py`): its physics steps per
   second against the bare loop's on the same model, controls and grip events, with random
   set-points, random residuals and zero residuals (`gym_ratio`: the lowest; needs
   Gymnasium, `pip install -e '.[gym]'`).
5. Peak memory (max resident set size) of this process and of its largest child.

Timings are medians over `--rounds` repetitions, the sides compared taken in turn so that a
change of machine load hits them alike; the load average is printed. `--json FILE` writes
the figures, with engine_ratio (C engine / bare loop, the lower of the two trials; above 1:
faster), gym_ratio (the Gymnasium environment at 50 Hz / bare loop, the lowest of its
cases), threads_speedup (the step's trials on `--workers` threads against one),
learn_default_s and learn_workers1_s (median wall s).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

from brachi.config import load_scenario
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.learning import make_learner
from brachi.learning.pool import TrialPool
from brachi.learning.session import problem_of, trial_seed
from brachi.sim.chunks import ChunkStepper
from brachi.sim.task import hang

ROOT = Path(__file__).resolve().parents[1]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


def raw_replay(runner: TrialRunner, trial: TrialResult) -> tuple[float, int, np.ndarray]:
    """Replay `trial` (run with keep=True) with a bare mj_step loop; (seconds, steps, qpos)."""
    model, data, grips = runner.model, runner.data, runner.grips
    steps = len(trial.actual) - 1  # the engine stops before stepping its last record
    u = trial.desired[:steps].copy()
    if trial.catch_time is not None:  # the controller holds its set-points from the catch
        k = int(round(trial.catch_time / runner.dt))
        u[k:] = trial.desired[k]
    events: dict[int, list] = {}
    for t, kind, side, bar in trial.events:  # a grip changes just before the step at t
        events.setdefault(int(round(t / runner.dt)), []).append((kind, side, bar))
    state = hang(model, data, grips, runner.scenario,
                 dict(zip(runner.joints, trial.desired[0], strict=True)))
    ctrl, step = data.ctrl, mujoco.mj_step
    start = 0
    t0 = time.perf_counter()
    for stop in [*sorted(k for k in events if k < steps), steps]:
        for i in range(start, stop):
            ctrl[:] = u[i]
            step(model, data)
        for kind, side, bar in events.get(stop, []) if stop < steps else []:
            if kind == "close":
                grips.close(model, data, state, side, bar)
            else:
                grips.open(data, state, side, why=kind)
        start = stop
    return time.perf_counter() - t0, steps, data.qpos.copy()


class _Clock:
    """Seconds spent in a method of a class while installed (`with _Clock(cls, name):`)."""

    def __init__(self, cls: type, name: str) -> None:
        self.cls, self.name, self.seconds = cls, name, 0.0
        self.original = getattr(cls, name)

    def __enter__(self) -> _Clock:
        original = self.original

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - t0

        setattr(self.cls, self.name, timed)
        return self

    def __exit__(self, *exc: object) -> None:
        setattr(self.cls, self.name, self.original)


def engine_vs_raw(fast: TrialRunner, slow: TrialRunner, values: dict[str, float] | None,
                  rounds: int) -> dict:
    """Steps/s of the bare loop, the C engine (`fast`) and the Python loop (`slow`); the C
    engine's step loop alone and its rollout calls alone, as a rate of the trial's steps."""
    trial = slow.run(values, seed=0, keep=True)
    fast.reuse_prefix = False  # every run from the start, as the other two
    raw, c, py, loop, calls, same, free = [], [], [], [], [], True, 0.0
    for _ in range(rounds):
        seconds, steps, qpos = raw_replay(slow, trial)
        raw.append(steps / seconds)
        for runner, rates in ((fast, c), (slow, py)):
            with _Clock(ChunkStepper, "run") as stepping, _Clock(ChunkStepper, "_rollout") as ro:
                t0 = time.perf_counter()
                result = runner.run(values, seed=0)
                rates.append(steps / (time.perf_counter() - t0))
            if runner is fast:
                loop.append(steps / stepping.seconds)
                calls.append(steps / ro.seconds)
                free = fast.steps_free / fast.steps_in_c
            same = same and bool(np.array_equal(qpos, runner.data.qpos)) and \
                result.summary() == trial.summary()

    def ratio(rates: list[float]) -> float:
        return statistics.median(e / r for e, r in zip(rates, raw, strict=True))

    return {"steps": steps, "caught": trial.caught, "raw": statistics.median(raw),
            "c": statistics.median(c), "python": statistics.median(py),
            "ratio": ratio(c), "python_ratio": ratio(py), "step_loop_ratio": ratio(loop),
            "rollout_ratio": ratio(calls), "without_collision_detection": free,
            "same_state": same}


def step_trials(scenario, tree, workers: int, rounds: int, reuse: bool) -> dict:
    """Step 1 of the paper's rule: its trials on one runner, then on `workers` threads;
    reuse: each runner starts a trial from the previous one's release (learning does)."""
    names = list(scenario.learning.coefficients)
    problem = problem_of(scenario, np.ones(len(names)), names)
    points = make_learner("newton", problem).propose()
    jobs = [(i, dict(zip(names, p.x.tolist(), strict=True)), trial_seed(scenario.seed, i))
            for i, p in enumerate(points)]
    runner = TrialRunner(scenario, tree)
    runner.reuse_prefix = reuse  # the worker threads' clones copy it
    pool = TrialPool(scenario, tree, workers, runner=runner)
    ready = pool.wait_ready()
    try:
        serial, parallel, cpu = [], [], []
        same = True
        for _ in range(rounds):
            t0, c0 = time.perf_counter(), time.process_time()
            one = [pool.runner.run(values, seed=seed) for _, values, seed in jobs]
            serial.append(time.perf_counter() - t0)
            c1 = time.process_time()
            t0 = time.perf_counter()
            pool.start(jobs)
            many = [pool.result(i) for i, _, _ in jobs]
            parallel.append(time.perf_counter() - t0)
            cpu.append((time.process_time() - c1) / (c1 - c0))
            same = same and [r.summary() for r in one] == [r.summary() for r in many]
    finally:
        pool.close()
    return {"trials": len(jobs), "workers": workers, "ready": ready, "reuse": reuse,
            "one_s": statistics.median(serial), "many_s": statistics.median(parallel),
            "speedup": statistics.median(s / p for s, p in zip(serial, parallel, strict=True)),
            "cpu_ratio": statistics.median(cpu), "same": same}


def bare_threads(runner: TrialRunner, workers: int, rounds: int, steps: int = 3000) -> dict:
    """The machine's own ceiling for `step_trials`: `workers` rollouts of `steps` steps from
    the hang, each on its own model copy, with no Python between steps, one after another on
    one thread against all at once on `workers` threads."""
    runners = [runner] + [runner.clone() for _ in range(workers - 1)]
    jobs = []
    for r in runners:
        model, data = r.model, r.data
        hang(model, data, r.grips, r.scenario, {})
        size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        init = np.empty((1, size))
        mujoco.mj_getState(model, data, init[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
        jobs.append((model, data, init, np.tile(data.ctrl, (1, steps, 1)),
                     np.empty((1, steps, size)), np.empty((1, steps, model.nsensordata))))

    def roll(job: tuple) -> None:
        model, data, init, ctrl, state, sensors = job
        rollout.Rollout(nthread=0).rollout([model], [data], init, ctrl, nstep=steps,
                                           state=state, sensordata=sensors, skip_checks=True)

    serial, parallel, cpu = [], [], []
    for _ in range(rounds):
        t0, c0 = time.perf_counter(), time.process_time()
        for job in jobs:
            roll(job)
        serial.append(time.perf_counter() - t0)
        c1 = time.process_time()
        threads = [threading.Thread(target=roll, args=(job,)) for job in jobs]
        t0 = time.perf_counter()
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        parallel.append(time.perf_counter() - t0)
        cpu.append((time.process_time() - c1) / (c1 - c0))
    return {"workers": workers, "steps": steps,
            "speedup": statistics.median(s / p for s, p in zip(serial, parallel, strict=True)),
            "cpu_ratio": statistics.median(cpu)}


def cpu_line(ratio: float, workers: int) -> str:
    """What the CPU time says of a parallel run: the same work's CPU seconds on `workers`
    threads over one thread's. A thread waiting for the GIL or a lock uses none, so above 1
    the cores themselves ran slower side by side (a host's shared cores), which caps the
    speedup at `workers / ratio`; below 1 the machine ran faster during the parallel side."""
    cap = (f"at most {workers / ratio:.2f} x on {workers} threads" if ratio > 1
           else "no slower side by side")
    return f"CPU time of the same work on {workers} threads: {ratio:.2f} x one thread's ({cap})"


def learn_walls(rounds: int) -> tuple[dict, dict]:
    """`learn_wall` with the default workers and with one, taken in turn; the medians."""
    runs: dict[int | None, list[dict]] = {None: [], 1: []}
    for _ in range(rounds):
        for workers, done in runs.items():
            done.append(learn_wall(workers))
    out = []
    for done in runs.values():
        walls = [r["wall_s"] for r in done]
        out.append({**done[0], "wall_s": statistics.median(walls), "walls": walls,
                    "learn_s": statistics.median(r["learn_s"] or math.nan for r in done),
                    "same": all(r["coefficients"] == done[0]["coefficients"] for r in done)})
    return out[0], out[1]


def learn_wall(workers: int | None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        cmd = [sys.executable, "-m", "brachi", "learn", str(OVERHAND), "--no-report",
               "--out", str(out), *(["--workers", str(workers)] if workers else [])]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp, check=False)
        wall = time.perf_counter() - t0
        doc = json.loads((out / "result.json").read_text()) if proc.returncode in (0, 1) \
            else {}
    return {"exit": proc.returncode, "wall_s": wall, "learn_s": doc.get("wall_time"),
            "trials": doc.get("n_trials"), "success": doc.get("success"),
            "coefficients": doc.get("coefficients")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="trial runners for the parallel step (default: the cores)")
    parser.add_argument("--rounds", type=int, default=7, help="repetitions per timing")
    parser.add_argument("--learn-rounds", type=int, default=5,
                        help="repetitions of each `brachi learn` run")
    parser.add_argument("--gym-episodes", type=int, default=2,
                        help="episodes of the Gymnasium environment per round and case")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the figures here")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} "
          f"{os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}; mujoco {mujoco.__version__}")

    learned, serial_learn = learn_walls(args.learn_rounds)
    scenario, tree = load_scenario(OVERHAND)
    fast, slow = TrialRunner(scenario, tree), TrialRunner(scenario, tree, engine="python")
    print("\ntrial engines against a bare mj_step loop (same model, controls, grip events):")
    engines = {}
    for key, label, values in (("untuned", "untuned trial (misses)", None),
                               ("learned", "learned trial (catches)", learned["coefficients"])):
        r = engines[key] = engine_vs_raw(fast, slow, values, args.rounds)
        print(f"  {label:<24} {r['steps']} steps: bare loop {r['raw']:6.0f} steps/s; C engine "
              f"{r['c']:6.0f}, {r['ratio']:.2f} x; Python loop engine {r['python']:6.0f}, "
              f"{r['python_ratio']:.2f} x{'' if r['same_state'] else '  (results differ!)'}")
        print(f"  {'':<24} the C engine's step loop alone {r['step_loop_ratio']:.2f} x, its "
              f"rollout calls alone {r['rollout_ratio']:.2f} x the bare loop; "
              f"{r['without_collision_detection']:.0%} of its steps without collision detection")
    steps = {}
    for reuse, label in ((False, "each from the start"), (True, "from the last release")):
        s = steps[reuse] = step_trials(scenario, tree, args.workers, args.rounds, reuse)
        print(f"\nthe {s['trials']} trials of over-hand step 1 ({label}): 1 thread "
              f"{s['one_s']:.3f} s, {s['workers']} threads {s['many_s']:.3f} s, speedup "
              f"{s['speedup']:.2f} x{'' if s['same'] else '  (results differ!)'}"
              f"{'' if s['ready'] else '  (workers not ready!)'}")
        print(f"  {cpu_line(s['cpu_ratio'], s['workers'])}")
    bare = bare_threads(TrialRunner(scenario, tree), args.workers, args.rounds)
    print(f"\nthe machine's ceiling: {bare['workers']} bare rollouts of {bare['steps']} steps "
          f"(no Python), one thread against {bare['workers']}: speedup {bare['speedup']:.2f} x")
    print(f"  {cpu_line(bare['cpu_ratio'], bare['workers'])}")
    print(f"\nbrachi learn scenarios/overhand.yaml --no-report (subprocess, median of "
          f"{args.learn_rounds}):")
    for label, r in (("default workers", learned), ("--workers 1", serial_learn)):
        print(f"  {label:<16} exit {r['exit']}, {r['wall_s']:.2f} s wall (learning "
              f"{r['learn_s']:.2f} s, {r['trials']} trials, success {r['success']})"
              f"{'' if r['same'] else '  (runs differ!)'}")
    gym = None
    try:
        import gym_speed

        gym = gym_speed.gym_speed(args.rounds, args.gym_episodes)
        print()
        gym_speed.report(gym)
    except ImportError as exc:  # Gymnasium is an extra
        print(f"\nthe Gymnasium environment: not measured ({exc})")
    me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"\npeak memory: this process {me:.0f} MB, largest child {kids:.0f} MB")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    if args.json:
        doc = {"engine_ratio": min(r["ratio"] for r in engines.values()),
               "gym_ratio": gym and gym["gym_ratio"], "gym": gym,
               "threads_speedup": steps[False]["speedup"],
               "threads_speedup_reusing": steps[True]["speedup"],
               "bare_threads_speedup": bare["speedup"],
               "threads_cpu_ratio": steps[False]["cpu_ratio"],
               "bare_threads_cpu_ratio": bare["cpu_ratio"],
               "learn_default_s": learned["wall_s"],
               "learn_workers1_s": serial_learn["wall_s"], "engines": engines,
               "step": {"cold": steps[False], "reusing": steps[True]},
               "learn": {"default": learned, "workers1": serial_learn},
               "load_average": os.getloadavg(), "mujoco": mujoco.__version__}
        args.json.write_text(json.dumps(doc, indent=2) + "\n")


if __name__ == "__main__":
    main()
