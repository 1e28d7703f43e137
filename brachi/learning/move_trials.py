"""The trials of one later move, from the `MoveStart` the move before left: what `learn` runs
for a later move, and where each held trial left the robot.

A trial runs the move from its start to the next bar (`ContinuousRunner.run_moves` of one
move) and is measured in the first move's frame (a right-handed move on the mirrored
markers, x-signed indices flipped back), so one p* serves every move. Each held trial keeps
where the next move starts and its pace and energy. A held trial fed back from a run's
records (resuming) was not simulated: `ensure` runs it once more, to the bit, when its start
or pace is asked for.
"""

from __future__ import annotations

import json
import math

from brachi.config.errors import ConfigError, Problem
from brachi.config.models import Scenario
from brachi.engine.continuous import ContinuousRunner, MoveStart
from brachi.engine.mirror import mirror_flips
from brachi.engine.trial import TrialResult
from brachi.measure import indices

__all__ = ["PACE", "MoveTrials", "move_scenario"]

PACE = ("catch_to_catch", "speed", "positive_work", "cost_of_transport", "peak_joint_speed")
"""A held move's pace and energy: catch-to-catch time (s), speed along the ladder (m/s), the
servos' positive work (J), cost of transport (J/(kg m)), each joint's largest speed (rad/s)."""


def key(coeffs: dict[str, float]) -> tuple:
    """A trial's every coefficient, as one hashable value."""
    return tuple(sorted(coeffs.items()))


class MoveTrials:
    """Trials of one move from its `MoveStart`, shaped like `TrialRunner` for `learn`."""

    def __init__(self, runner: ContinuousRunner, start: MoveStart,
                 initial: dict[str, float], specs: dict | None = None) -> None:
        self.runner, self.start, self.initial = runner, start, dict(initial)
        specs = runner.scenario.indices if specs is None else specs  # with the move's p*
        self.specs = dict(specs)
        self.flip = {n: mirror_flips(s) for n, s in specs.items()}
        self.after: dict[tuple, MoveStart] = {}  # coefficients -> where the next move starts
        self.paces: dict[tuple, dict] = {}  # coefficients -> the held move's pace and energy
        self.recorded: dict[tuple, tuple[dict, int, str]] = {}  # (record, seed, its file)

    def coefficients(self, values: dict[str, float] | None = None) -> dict[str, float]:
        return self.runner.coefficients(self.initial, values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        coeffs = self.coefficients(values)
        result = self.runner.run_moves(1, plan=[coeffs], start=self.start, seed=seed)
        move = result.moves[0]
        sign = -1.0 if move.free_hand != self.runner.free else 1.0
        perf = {n: move.performance.get(n, math.nan) * (sign if self.flip[n] else 1.0)
                for n in self.specs}
        held = bool(move.caught and not result.fell and result.failure is None
                    and result.stop_reason.endswith("moves done"))
        if held:
            self.after[key(coeffs)] = result.starts[-1]
            self.paces[key(coeffs)] = {n: getattr(move, n) for n in PACE}
        return TrialResult(
            coefficients=coeffs, caught=move.caught, held=held, catch_time=move.catch_time,
            release_time=move.locomotion_time, bar_to_bar=move.bar_to_bar,
            performance=perf, errors=indices.errors(self.specs, perf),
            within_tolerance=indices.within_tolerance(self.specs, perf),
            cost=indices.cost(self.specs, perf), peak_torque={},
            closest_approach=move.closest_approach, approach_speed=move.approach_speed,
            catch_work=move.catch_work, catch_peak_force=move.catch_peak_force,
            failure=result.failure or (result.stop_reason if result.fell else None),
            warnings=list(result.warnings))

    def keep(self, entry: dict, seed: int, where: str) -> None:
        """A recorded held trial (its record, tracker seed and the file it was read from),
        fed to the learner without being run: run once by `ensure` if its start or pace is
        asked for."""
        self.recorded[key(entry["coefficients"])] = (entry, seed, where)

    def ensure(self, coeffs: dict[str, float]) -> None:
        """The held trial of these (every) coefficients simulated, if it was only fed back
        from the records: ConfigError when running it does not give its record to the bit."""
        k = key(coeffs)
        if k in self.after or k not in self.recorded:
            return
        entry, seed, where = self.recorded[k]
        again = self.run(dict(coeffs), seed=seed).summary()
        if json.dumps(again) != json.dumps({name: entry[name] for name in again}):
            raise ConfigError([Problem(where, 1, 1, "", f"the recorded held catch of trial "
                                       f"{entry['index']} is not what running it again gives: "
                                       "the run was made by another brachi, or on other "
                                       "physics")])

    def start_after(self, coefficients: dict[str, float]) -> MoveStart | None:
        """Where the next move starts after the held trial with these coefficients."""
        coeffs = self.coefficients(coefficients)
        self.ensure(coeffs)
        return self.after.get(key(coeffs))

    def pace(self, coefficients: dict[str, float]) -> dict:
        """The held trial's pace and energy (`PACE`), by its coefficients; None each when it
        held none."""
        coeffs = self.coefficients(coefficients)
        self.ensure(coeffs)
        return dict(self.paces.get(key(coeffs), dict.fromkeys(PACE)))

    def merge(self, other: MoveTrials) -> None:
        """Another attempt's held trials (and recorded ones) beside these."""
        self.after = {**other.after, **self.after}
        self.paces = {**other.paces, **self.paces}
        self.recorded = {**other.recorded, **self.recorded}


def move_scenario(scenario: Scenario) -> Scenario:
    """The scenario as a later move's learning sees it: `continuous`'s learner, coefficients,
    steps and success rule in place of `learning`'s, `continuous.indices` (when given) in
    place of `indices`, and `continuous.targets` in place of `targets` (resolved for each
    move's gap and rise by `MoveSession.learn_move`)."""
    spec, learning = scenario.continuous, scenario.learning
    later = {n: scenario.indices[n] if s == "same" else s for n, s in spec.indices.items()}
    return scenario.model_copy(update={"indices": later or scenario.indices,
                                       "targets": spec.targets,
                                       "learning": learning.model_copy(update={
        "learner": spec.learner or learning.learner,
        "coefficients": list(spec.coefficients or learning.coefficients),
        "max_steps": spec.max_steps or learning.max_steps,
        "max_change": spec.max_change or learning.max_change,
        "success": spec.success})})
