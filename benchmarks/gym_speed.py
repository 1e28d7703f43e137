"""How fast the Gymnasium environment advances the physics: `python benchmarks/gym_speed.py`.

`gymnasium.make("brachi/Overhand-v0", control_hz=50, action_mode=...)`, as an RL library
gets it (Gymnasium's wrappers included), runs whole episodes, resets included, with
  - random set-points (uniform in the joint ranges, a new one every action),
  - random residuals (uniform in [-1, 1], times the residual scale),
  - zero residuals (the untuned trial, set-points from the tree at every physics step),
the actions drawn before the clock starts. Against it, a bare loop `data.ctrl[:] = u[i];
mj_step(model, data)` on the same compiled model replays each episode's controls and grip
events (the same physics: the final states are compared bit for bit), timed from the hang.
The ratio is the environment's physics steps per second over the bare loop's (above 1:
faster): each episode timed, then its replay at once, the median over the episodes; beside
it the same ratio by CPU time (`time.process_time`: what the two used of a core, which a busy
machine disturbs less than the wall clock). `bench.py` reports the lowest
of the three as `gym_ratio`. `--json FILE` writes the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import mujoco
import numpy as np

CASES = (("setpoints", "random"), ("residual", "random"), ("residual", "zero"))


def bare_replay(runner, posture: dict[str, float], u: np.ndarray,
                events: list) -> tuple[float, float, np.ndarray]:
    """Seconds (wall, CPU) of a bare mj_step loop of controls `u` (one row a physics step)
    from the hang, each grip event (time, kind, side, bar) applied just before its step;
    the final qpos."""
    from brachi.sim.task import hang

    model, data, grips = runner.model, runner.data, runner.grips
    at: dict[int, list] = {}
    for t, kind, side, bar in events:
        at.setdefault(int(round(t / runner.dt)), []).append((kind, side, bar))
    state = hang(model, data, grips, runner.scenario, posture)
    ctrl, step, steps = data.ctrl, mujoco.mj_step, len(u)
    start = 0
    t0, c0 = time.perf_counter(), time.process_time()
    for stop in [*sorted(k for k in at if k < steps), steps]:
        for i in range(start, stop):
            ctrl[:] = u[i]
            step(model, data)
        for kind, side, bar in at.get(stop, []) if stop < steps else []:
            if kind == "close":
                grips.close(model, data, state, side, bar)
            else:
                grips.open(data, state, side, why=kind)
        start = stop
    return time.perf_counter() - t0, time.process_time() - c0, data.qpos.copy()


def controls(env, actions: list[np.ndarray], steps: int) -> np.ndarray:
    """The set-points the episode applied at each of its `steps` physics steps."""
    sim = env.unwrapped
    k = sim.substeps
    if sim.options.residual:
        episode = sim.episode
        catch = episode.schedule.catch_step
        rows = np.arange(steps) if catch is None else np.minimum(np.arange(steps), catch)
        offsets = np.repeat(np.array(actions[:-(-steps // k)]), k, axis=0)[:steps]
        return episode.desired[rows] + offsets * sim.options.residual_scale
    return np.repeat(np.array(actions[:-(-steps // k)]), k, axis=0)[:steps]


def measure(mode: str, policy: str, rounds: int, episodes: int, seed: int = 0) -> dict:
    """`rounds` x `episodes` episodes, each timed and then replayed by the bare loop at
    once (a pair close in time: the machine's load hits both alike); the medians."""
    import gymnasium

    import brachi.envs.gym  # noqa: F401  (registers the ids)

    env = gymnasium.make("brachi/Overhand-v0", control_hz=50, action_mode=mode)
    sim = env.unwrapped
    space, rng = env.action_space, np.random.default_rng(seed)
    rates, bare, cpu, same, lengths = [], [], [], True, []
    env.reset(seed=seed)  # the model compiled and the engine's buffers made, before timing
    for _ in range(rounds * episodes):
        plan = [(rng.uniform(space.low, space.high) if policy == "random"
                 else np.zeros(space.shape)) for _ in range(sim.max_steps)]
        t0, c0 = time.perf_counter(), time.process_time()
        env.reset()
        for k, action in enumerate(plan):  # noqa: B007  (k: the actions taken)
            *_, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
        seconds, used = time.perf_counter() - t0, time.process_time() - c0
        n = sim.physics_steps
        qpos = sim.data.qpos.copy()
        replay, replay_cpu, final = bare_replay(sim.runner, sim.episode.posture,
                                    controls(env, plan[:k + 1], n),
                                    list(sim.episode.state.events))
        same = same and bool(np.array_equal(final, qpos))
        rates.append(n / seconds)
        bare.append(n / replay)
        cpu.append(replay_cpu / used)
        lengths.append(n)
    env.close()
    ratios = [e / b for e, b in zip(rates, bare, strict=True)]
    return {"mode": mode, "policy": policy, "control_hz": 50, "episodes": len(ratios),
            "physics_steps_per_episode": statistics.median(lengths),
            "env": statistics.median(rates), "raw": statistics.median(bare),
            "ratio": statistics.median(ratios), "ratio_range": [min(ratios), max(ratios)],
            "cpu_ratio": statistics.median(cpu), "cpu_ratio_range": [min(cpu), max(cpu)],
            "same_state": same}


def gym_speed(rounds: int, episodes: int) -> dict:
    """Every case of CASES; gym_ratio: the lowest ratio."""
    cases = [measure(mode, policy, rounds, episodes) for mode, policy in CASES]
    return {"gym_ratio": min(c["ratio"] for c in cases), "cases": cases}


def report(figures: dict) -> None:
    print("the Gymnasium environment at 50 Hz against a bare mj_step loop (same model, "
          "controls, grip events):")
    for c in figures["cases"]:
        print(f"  {c['mode']:<9} {c['policy']:<6} {c['physics_steps_per_episode']:.0f} steps "
              f"an episode: bare loop {c['raw']:6.0f} steps/s; environment {c['env']:6.0f}, "
              f"{c['ratio']:.2f} x (episodes {c['ratio_range'][0]:.2f}-"
              f"{c['ratio_range'][1]:.2f}){'' if c['same_state'] else '  (states differ!)'}")
        print(f"  {'':<16} by CPU time {c['cpu_ratio']:.2f} x (episodes "
              f"{c['cpu_ratio_range'][0]:.2f}-{c['cpu_ratio_range'][1]:.2f})")
    print(f"  gym_ratio {figures['gym_ratio']:.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="repetitions per timing")
    parser.add_argument("--episodes", type=int, default=4, help="episodes per repetition")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the figures here")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; "
          f"mujoco {mujoco.__version__}")
    figures = gym_speed(args.rounds, args.episodes)
    report(figures)
    if args.json:
        args.json.write_text(json.dumps({**figures, "load_average": os.getloadavg(),
                                         "mujoco": mujoco.__version__}, indent=2) + "\n")


if __name__ == "__main__":
    main()
