"""Learning the periodic move of continuous locomotion.

A trial here is `continuous.learn_moves` moves in a row: the first with the coefficients
already learned, the later ones (arms' roles swapped each move) with the coefficients being
learned. Its performance is the indices of the first later move that missed, or of the last
move when all caught, in the first move's frame (a right-handed move is measured on the
mirrored markers, and its x-signed indices are flipped back). It succeeds when every move's
catch is sensed and the robot still hangs `trial.hold` after the last. Judging the last of
several moves learns a move that repeats itself, not one that only follows the first.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

from brachi.config.models import BehaviourTree, Scenario
from brachi.learning.session import LearnResult, learn
from brachi.locomotion import ContinuousRunner, mirror_flips
from brachi.measure import indices
from brachi.run_folder import RunFolder
from brachi.trial import TrialResult


class PeriodicTrials:
    """The several-move trial function, shaped like `TrialRunner` for `learn`."""

    def __init__(self, scenario: Scenario, tree: BehaviourTree, first: dict[str, float]):
        self.engine = ContinuousRunner(scenario, tree)
        self.first = dict(first)
        self.moves = scenario.continuous.learn_moves
        self.specs = dict(scenario.indices)
        self.flip = {n: mirror_flips(s) for n, s in self.specs.items()}

    def coefficients(self, values: dict[str, float] | None = None) -> dict[str, float]:
        return self.engine.coefficients(self.first, values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        result = self.engine.run_moves(self.moves, first=self.first, periodic=values, seed=seed)
        later = result.moves[1:]
        judged = next((m for m in later if not m.caught), later[-1] if later else None)
        mirrored_move = judged is not None and judged.free_hand != self.engine.free
        perf = {n: (judged.performance.get(n, math.nan) if judged else math.nan)
                * (-1.0 if mirrored_move and self.flip[n] else 1.0) for n in self.specs}
        caught = result.moves_completed == self.moves
        second = judged
        return TrialResult(
            coefficients=self.coefficients(values), caught=caught,
            held=caught and not result.fell and result.moves_completed == self.moves,
            catch_time=second.catch_time if second else None,
            release_time=second.locomotion_time if second else None,
            bar_to_bar=second.bar_to_bar if second else None,
            performance=perf, errors=indices.errors(self.specs, perf),
            within_tolerance=indices.within_tolerance(self.specs, perf),
            cost=indices.cost(self.specs, perf), peak_torque={},
            failure=result.stop_reason if result.fell else None)


def periodic_scenario(scenario: Scenario) -> Scenario:
    """The scenario as the periodic learning sees it: its coefficients to learn."""
    names = scenario.continuous.periodic_coefficients or scenario.learning.coefficients
    return scenario.model_copy(update={
        "learning": scenario.learning.model_copy(update={"coefficients": list(names)}),
    })


def learn_periodic(scenario: Scenario, tree: BehaviourTree, first: dict[str, float],
                   on_trial: Callable | None = None) -> LearnResult:
    """Learn the periodic move's coefficients, starting from the first move's."""
    trials = PeriodicTrials(scenario, tree, first)
    return learn(periodic_scenario(scenario), tree, None, on_trial=on_trial, runner=trials)


def add_periodic(run_dir: Path, scenario: Scenario, tree: BehaviourTree,
                 first: dict[str, float], on_trial: Callable | None = None) -> LearnResult:
    """Learn the periodic move and record it in the run folder: `periodic:` in learned.yaml,
    `periodic` (success, steps, n_trials, coefficients, notes, rail_events, trials) in
    result.json."""
    result = learn_periodic(scenario, tree, first, on_trial)
    RunFolder(run_dir).add_periodic(result.success, result.message, result.steps,
                                    result.n_trials, result.coefficients, result.trials,
                                    result.notes)
    return result
