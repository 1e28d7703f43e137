"""A move run from a saved `MoveStart` is the move the run it came from made, bit for bit."""

from pathlib import Path

import numpy as np

from brachi.config import load_scenario
from brachi.engine.continuous import ContinuousRunner

ROOT = Path(__file__).resolve().parents[2]


def test_a_run_from_a_move_start_repeats_the_rest_of_the_run() -> None:
    scenario, tree = load_scenario(ROOT / "scenarios" / "continuous.yaml",
                                   ["ladder.count=4", "continuous.moves=1"])
    runner = ContinuousRunner(scenario, tree)
    # move 0 with a tuned reach catches bar 1 (the overhand scenario's learned point)
    first = {"r3": 1.0, "t3": 0.932, "r4": 1.047, "t4": 0.994, "r5": 1.421, "r6": 1.46}
    whole = runner.run_moves(2, plan=[first])
    assert whole.moves[0].caught and len(whole.starts) == 1
    start = whole.starts[0]
    assert start.index == 1 and start.from_bar == 1 and start.free_hand == "r"
    part = runner.run_moves(1, plan=[first], start=start)
    again, later = part.moves[0], whole.moves[1]
    assert (again.index, again.from_bar, again.to_bar) == (1, 1, 2)
    assert again.release_time == later.release_time
    assert again.catch_time == later.catch_time and again.caught == later.caught
    assert again.closest_approach == later.closest_approach
    assert again.performance == later.performance  # the same track: the same floats
    # and the run from the start does not depend on what the runner simulated before it
    runner.run_moves(1)
    assert runner.run_moves(1, plan=[first], start=start).moves[0].performance == \
        later.performance


def test_a_move_start_holds_the_whole_integration_state() -> None:
    scenario, tree = load_scenario(ROOT / "scenarios" / "continuous.yaml",
                                   ["ladder.count=3", "continuous.moves=1"])
    runner = ContinuousRunner(scenario, tree)
    first = {"r3": 1.0, "t3": 0.932, "r4": 1.047, "t4": 0.994, "r5": 1.421, "r6": 1.46}
    start = runner.run_moves(1, plan=[first]).starts[0]
    assert start.time == start.step * runner.dt
    assert np.all(np.isfinite(start.state)) and start.grips.holding == {"l": 1, "r": -1}


def test_a_uniform_ladder_and_its_expansion_run_the_same_trial() -> None:
    from brachi.engine.trial import TrialRunner

    scenario, tree = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    bar_by_bar = scenario.model_copy(update={"ladder": scenario.ladder.expanded()})
    values = {"r5": 1.4, "r6": 1.45}
    assert TrialRunner(scenario, tree).run(values).summary() == \
        TrialRunner(bar_by_bar, tree).run(values).summary()
