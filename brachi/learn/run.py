"""A learn run: the paper's rule driving trials, with results written as they come."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from brachi.config.models import BehaviourTree, Scenario
from brachi.learn.newton import (
    SingularStep,
    clamp_step,
    damped_step,
    newton_step,
    probe_points,
)
from brachi.trial import TrialResult, TrialRunner

OnTrial = Callable[[int, int, TrialResult], None]


@dataclass
class LearnResult:
    success: bool
    steps: int
    n_trials: int
    coefficients: dict[str, float]
    trials: list[dict] = field(default_factory=list)
    message: str = ""
    notes: list[str] = field(default_factory=list)
    wall_time: float = 0.0
    best: TrialResult | None = None


def write_atomic(path: Path, text: str) -> None:
    """Write `text` to `path` so a reader never sees half a file."""
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "w", encoding="utf-8") as handle:
        handle.write(text)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def trial_seed(seed: int, index: int) -> int:
    """The tracker-noise seed of trial `index` of a run seeded with `seed`."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def succeeded(scenario: Scenario, trial: TrialResult) -> bool:
    """The success rule: a held catch (and, if asked, every index within tolerance)."""
    if not trial.success:
        return False
    if scenario.learning.success == "catch_and_tolerance":
        return all(trial.within_tolerance.values())
    return True


def learn(scenario: Scenario, tree: BehaviourTree, out: Path | None = None,
          on_trial: OnTrial | None = None, runner: TrialRunner | None = None) -> LearnResult:
    """Learn the scenario's coefficients with the paper's Newton-Raphson rule.

    Writes trials.jsonl (a line per trial, flushed), then result.json and learned.yaml into
    `out` when given.
    """
    runner = runner or TrialRunner(scenario, tree)
    spec = scenario.learning
    names = list(spec.coefficients)
    start = runner.coefficients()
    r = np.array([start[n] for n in names], float)
    target = np.array([s.target for s in scenario.indices.values()], float)
    trials: list[dict] = []
    t_start = time.perf_counter()
    log = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        log = open(out / "trials.jsonl", "w", encoding="utf-8")  # noqa: SIM115

    def run(step: int, values: np.ndarray, role: str) -> TrialResult:
        index = len(trials)
        res = runner.run(dict(zip(names, values.tolist(), strict=True)),
                         seed=trial_seed(scenario.seed, index))
        entry = {"index": index, "step": step, "role": role, **res.summary()}
        trials.append(entry)
        if log is not None:
            log.write(json.dumps(entry) + "\n")
            log.flush()
        if on_trial is not None:
            on_trial(step, index, res)
        return res

    success, message, steps, best = False, "", 0, None
    notes: list[str] = []
    try:
        for step in range(1, spec.max_steps + 1):
            steps = step
            base = run(step, r, "current")
            best = base
            if succeeded(scenario, base):
                success = True
                message = f"caught and held at step {step}"
                break
            if step == spec.max_steps:
                message = f"no held catch within {spec.max_steps} steps"
                break
            R = probe_points(r, spec.alpha)
            P = np.empty((target.size, R.shape[1]))
            P[:, 0] = list(base.performance.values())
            for j in range(1, R.shape[1]):
                P[:, j] = list(run(step, R[:, j], f"probe {names[j - 1]}").performance.values())
            if not np.all(np.isfinite(P)):
                message = f"step {step}: a trial failed, no finite performance to learn from"
                break
            try:
                dr = newton_step(R, P, target).dr
            except SingularStep as err:
                dr = damped_step(R, P, target)
                notes.append(f"step {step}: {err}; took a damped least-squares step instead")
            r = np.clip(r + clamp_step(dr, spec.max_change), *spec.bounds)
    finally:
        if log is not None:
            log.close()
    result = LearnResult(
        success=success, steps=steps, n_trials=len(trials),
        coefficients=dict(zip(names, r.tolist(), strict=True)), trials=trials,
        message=message, notes=notes, wall_time=time.perf_counter() - t_start, best=best)
    if out is not None:
        write_results(out, scenario, result)
    return result


def write_results(out: Path, scenario: Scenario, result: LearnResult) -> None:
    """result.json and learned.yaml, each written atomically."""
    best = result.trials[-1] if result.trials else {}
    doc = {
        "scenario": scenario.name,
        "success": result.success,
        "message": result.message,
        "notes": result.notes,
        "steps": result.steps,
        "n_trials": result.n_trials,
        "coefficients": result.coefficients,
        "caught": bool(best.get("caught", False)),
        "held": bool(best.get("held", False)),
        "bar_to_bar": best.get("bar_to_bar"),
        "seed": scenario.seed,
        "wall_time": result.wall_time,
        "trials": result.trials,
    }
    write_atomic(out / "result.json", json.dumps(doc, indent=2) + "\n")
    learned = {"scenario": scenario.name, "success": result.success,
               "coefficients": result.coefficients}
    write_atomic(out / "learned.yaml", yaml.safe_dump(learned, sort_keys=False))
