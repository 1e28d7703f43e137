"""Learned coefficients through brachi's Gymnasium environment, one physics step per action
(``control_hz=None``).

    python examples/gym_learned.py scenarios/overhand.yaml runs/overhand-<time>/learned.yaml
    python examples/gym_learned.py scenarios/overhand.yaml r5=1.42 r6=1.46 --set seed=1

Each action is the behaviour tree's set-points at that step
(`brachi.control.desired_trajectories`), held from the catch on as a trial holds them, so the
catch comes at the physics step `brachi trial SCENARIO --coefficients learned.yaml` reports.
Needs ``pip install 'brachi[gym]'``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import gymnasium
import numpy as np

import brachi.envs.gym  # noqa: F401  (registers brachi/Scenario-v0)
from brachi.config import load_scenario
from brachi.control import desired_trajectories, resolve_coefficients
from brachi.jobs import read_coefficients


def run(scenario: str, values: dict[str, float], overrides: Sequence[str] = (),
        seed: int = 0) -> tuple[dict, float, bool]:
    """One episode with the tree's set-points for `values`: the trial's summary (as `brachi
    trial --json` prints one), the return, and whether it terminated (a fall or a held
    catch) rather than ran out of time."""
    env = gymnasium.make("brachi/Scenario-v0", scenario=scenario, overrides=overrides,
                         coefficients=values,  # coefficients: the posture reset() hangs in
                         control_hz=None)  # an action every physics step
    sim = env.unwrapped
    coefficients = resolve_coefficients(sim.scenario, sim.tree, values)
    times = np.arange(sim.max_steps + 1) * sim.dt
    desired = desired_trajectories(sim.tree, sim.joints, coefficients, times)
    # MuJoCo clamps set-points to the joint ranges anyway: clipping changes nothing
    desired = np.clip(desired, env.action_space.low, env.action_space.high)
    _, info = env.reset(seed=seed)
    step, total, done = 0, 0.0, False
    while not done:
        caught = info["catch_time"]
        k = step if caught is None else min(step, round(caught / sim.dt))
        _, reward, terminated, truncated, info = env.step(desired[k])
        total, step, done = total + reward, step + 1, terminated or truncated
    env.close()
    return info["trial"], total, terminated


def main(argv: Sequence[str] | None = None) -> tuple[dict, float, bool]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("coefficients", nargs="*",
                        help="a learned.yaml, or NAME=VALUE pairs (the rest as the scenario)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    if len(args.coefficients) == 1 and "=" not in args.coefficients[0]:
        _, tree = load_scenario(args.scenario, args.set)
        values = read_coefficients(args.coefficients[0], tree)
    else:
        values = {k: float(v) for k, v in (c.split("=", 1) for c in args.coefficients)}
    trial, total, terminated = run(args.scenario, values, args.set)
    print(f"caught {trial['caught']}, held {trial['held']}, catch at {trial['catch_time']} s, "
          f"cost {trial['cost']:.4f}, return {total:.4f}, terminated {terminated}")
    return trial, total, terminated


if __name__ == "__main__":
    main()
