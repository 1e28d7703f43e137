"""A failed trial does not end a run: the learners recover, say so in `notes`, and the loop
stops only after three failed trials in a row. On plain maps, then inside real learn runs
whose trials really diverge."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.jobs import learn_run
from brachi.learning import Point, Problem, make_learner
from brachi.learning.loop import MAX_FAILURES, drive
from brachi.learning.session import learn

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
N = 4
W = np.eye(N) * 2 + 0.3


def problem() -> Problem:
    return Problem(start=np.ones(N), target=W @ np.full(N, 1.2), tolerance=np.full(N, 1e-3),
                   names=("a", "b", "c", "d"))


def run(name: str, bad: set[int], budget: int = 40):
    """Drive learner `name` on p = W r, the trials whose index is in `bad` failing."""
    learner = make_learner(name, problem())
    asked: list[Point] = []

    def evaluate(index: int, step: int, point: Point) -> tuple[np.ndarray, bool]:
        asked.append(point)
        return (np.full(N, np.nan) if index in bad else W @ point.x), False

    return drive(learner, evaluate, budget), asked, learner


def test_a_failed_probe_runs_again_with_half_its_offset() -> None:
    outcome, asked, learner = run("newton", {2})
    assert [p.coefficient for p in asked[:5]] == [None, 0, 1, 2, 1]  # batch, then b again
    assert asked[4].x[1] - asked[0].x[1] == pytest.approx(0.025)
    assert asked[5].role == "current" and outcome.n_trials == 40
    assert learner.notes == ["step 1: the probe of b failed; running it again with half the "
                             "offset (0.025)"]
    # W from the half-offset probe is still exact on a linear map: step 2 lands on the root
    assert asked[5].x == pytest.approx(np.full(N, 1.2))


def test_a_probe_that_keeps_failing_is_left_out() -> None:
    outcome, asked, learner = run("newton", {2, 4, 5})
    offsets = [asked[k].x[1] - 1.0 for k in (2, 4, 5)]
    assert offsets == pytest.approx([0.05, 0.025, 0.0125])
    assert asked[6].role == "current"  # dropped: the step is taken without it
    assert "the probe of b failed 3 times; left out of W" in learner.notes[2]
    assert "W from 3 of 4 trials; took a damped least-squares step" in learner.notes[3]
    assert outcome.n_trials == 40  # and the run went on


def test_a_failed_current_point_goes_back_with_half_the_step() -> None:
    outcome, asked, learner = run("newton", {4, 5})
    first = asked[0].x
    step = asked[4].x - first  # step 2's point, whose trial failed: no probes run
    assert asked[4].role == "current" and asked[5].role == "current"
    assert asked[5].x == pytest.approx(first + 0.5 * step)
    assert asked[6].x == pytest.approx(first + 0.25 * step)
    assert [p.role for p in asked[6:10]] == ["current", "probe", "probe", "probe"]
    assert learner.notes[1].endswith("next: step 1's point plus 0.25 x the step taken from it")


def test_three_failed_trials_in_a_row_stop_the_run() -> None:
    outcome, asked, learner = run("newton", {4, 5, 6})
    assert not outcome.success and outcome.n_trials == 7 and MAX_FAILURES == 3
    assert outcome.message == ("stopped at step 4: 3 trials in a row failed (trials 4 to 6; "
                               "their `failure` says why)")
    assert learner.notes[-1] == outcome.message


def test_a_failed_start_point_has_nothing_to_go_back_to() -> None:
    outcome, asked, _ = run("newton", {0})
    assert outcome.n_trials == 1 and len(asked) == 1  # its probes were not run
    assert outcome.message == "step 1: the trial at the start point failed; nothing to go back to"


@pytest.mark.parametrize("name", ["broyden", "affine", "damped"])
def test_one_trial_learners_halve_a_failed_step(name: str) -> None:
    first = 4 if name == "broyden" else 5  # the first single-trial step
    outcome, asked, learner = run(name, {first}, budget=first + 3)
    best = min(asked[:first], key=lambda p: problem().cost(W @ p.x)).x  # of the first batch
    assert [p.role for p in asked[first:first + 2]] == ["current", "current"]
    full, half = asked[first].x - best, asked[first + 1].x - best
    assert np.abs(full).max() > 0.05  # a real step (the bounds and the max change do not bite)
    assert half == pytest.approx(0.5 * full)  # again from the best point, half as long
    assert len(learner.notes) == 1 and "failed" in learner.notes[0]
    assert outcome.n_trials == first + 3


@pytest.mark.parametrize("name", ["cma", "fdls", "bo"])
def test_baselines_score_a_failed_trial_and_note_it(name: str) -> None:
    outcome, asked, learner = run(name, {1}, budget=12)
    assert outcome.n_trials == 12 and any("failed" in note for note in learner.notes)


# --------------------------------------------------------------------------- real runs


class DivergingRunner:
    """A TrialRunner whose trials at the given calls really diverge: the servo gains and
    torque limits x300 for that trial, beyond what the 2 ms step can integrate."""

    def __init__(self, runner: TrialRunner, bad: set[int]) -> None:
        self.runner, self.bad, self.calls = runner, bad, 0

    def coefficients(self, values: dict[str, float] | None = None) -> dict[str, float]:
        return self.runner.coefficients(values)

    def run(self, values: dict[str, float] | None = None, seed: int = 0,
            keep: bool = False) -> TrialResult:
        call, self.calls = self.calls, self.calls + 1
        model = self.runner.model
        saved = [a.copy() for a in (model.actuator_gainprm, model.actuator_biasprm,
                                    model.actuator_forcerange)]
        if call in self.bad:
            model.actuator_gainprm[:, 0] *= 300
            model.actuator_biasprm[:, 1] *= 300
            model.actuator_forcerange[:] *= 300
        try:
            return self.runner.run(values, seed=seed, keep=keep)
        finally:
            model.actuator_gainprm[:], model.actuator_biasprm[:] = saved[0], saved[1]
            model.actuator_forcerange[:] = saved[2]


@pytest.fixture(scope="module")
def overhand() -> tuple:
    """Over-hand learned as the paper does: its rule on the paper's six coefficients, to the
    design's targets (the rails below are the paper's rule's)."""
    return paper(*load_scenario(OVERHAND))


def paper(scenario, tree) -> tuple:
    rule = scenario.learning.model_copy(update={
        "learner": "newton", "coefficients": ["r3", "r4", "r5", "r6", "t3", "t4"]})
    scenario = scenario.model_copy(update={"targets": None, "learning": rule})
    return scenario, tree, TrialRunner(scenario, tree)


@pytest.mark.slow
def test_a_diverging_probe_inside_a_learn_run(overhand: tuple, tmp_path: Path) -> None:
    scenario, tree, runner = overhand
    result = learn_run(tmp_path, scenario, tree, runner=DivergingRunner(runner, {2}))
    trials = [json.loads(line) for line in (tmp_path / "trials.jsonl").read_text().splitlines()]
    failed = trials[2]
    assert failed["role"] == "probe r4" and failed["failure"].startswith(
        "simulation diverged at t=")
    assert trials[6]["role"] == "probe r4" and trials[6]["failure"] is None
    assert trials[6]["coefficients"]["r4"] == pytest.approx(1.025)
    assert result.notes[0] == ("step 1: the probe of r4 failed; running it again with half "
                               "the offset (0.025)")
    assert result.success and result.n_trials == len(trials) > 7
    doc = json.loads((tmp_path / "result.json").read_text())
    assert doc["notes"] == result.notes and doc["success"]


@pytest.mark.slow
def test_a_diverging_current_point_inside_a_learn_run(overhand: tuple) -> None:
    scenario, tree, runner = overhand
    result = learn(scenario, tree, None, runner=DivergingRunner(runner, {6}))
    assert result.trials[6]["role"] == "current" and result.trials[6]["failure"]
    assert result.trials[7]["role"] == "current"  # its probes were not run
    start = result.trials[0]["coefficients"]
    for name in scenario.learning.coefficients:
        want = start[name] + 0.5 * (result.trials[6]["coefficients"][name] - start[name])
        assert result.trials[7]["coefficients"][name] == pytest.approx(want)
    assert "step 2: the trial at the current point failed" in result.notes[0]
    assert result.success, result.message


@pytest.mark.slow
def test_a_learn_that_cannot_succeed_in_time_exits_1_with_its_results(invoke,
                                                                      tmp_path: Path) -> None:
    out = tmp_path / "run"
    # over-hand learns at step 2: one step (the untuned trial alone) cannot
    done = invoke(*["learn", str(OVERHAND), "--max-steps", "1", "--out",
                                    str(out), "--no-report", "--workers", "1"])
    assert done.exit_code == 1, done.output
    assert "no success: steps 1, trials 1" in done.stdout
    assert "no held catch within 1 trial\n" in done.stderr
    doc = json.loads((out / "result.json").read_text())
    assert not doc["success"] and doc["n_trials"] == 1 == len(doc["trials"])
    assert len((out / "trials.jsonl").read_text().splitlines()) == 1
    assert (out / "learned.yaml").is_file()


def test_a_learn_out_of_steps_after_a_held_catch_outside_tolerance_says_so(
        overhand: tuple, tmp_path: Path) -> None:
    # the paper's rule's step 2 catches and holds with d_hand outside its band; success is
    # step 3
    scenario, tree, _ = overhand
    two = scenario.model_copy(update={"learning": scenario.learning.model_copy(
        update={"max_steps": 2})})
    out = tmp_path / "run"
    assert not learn_run(out, two, tree).success
    doc = json.loads((out / "result.json").read_text())
    held = [t for t in doc["trials"] if t["held"]]
    assert held and not any(all(t["within_tolerance"].values()) for t in held)
    assert doc["message"] == ("no held catch with every index within its tolerance in 7 "
                              f"trials ({len(held)} held catch outside it)")
