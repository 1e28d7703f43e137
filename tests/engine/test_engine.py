"""The C engine (`mujoco.rollout` in chunks, `brachi.sim.chunks`) gives the Python step loop's
trials to the bit: every field of every TrialResult, histories and track included."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.engine.trial import TrialResult, TrialRunner
from brachi.learning.session import learn
from brachi.measure.tracking import Track

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SIDEHAND = ROOT / "scenarios" / "sidehand.yaml"


def runners(path: Path, overrides: list[str]) -> tuple[TrialRunner, TrialRunner]:
    scenario, tree = load_scenario(path, overrides)
    return TrialRunner(scenario, tree), TrialRunner(scenario, tree, engine="python")


@pytest.fixture(scope="module")
def overhand() -> tuple[TrialRunner, TrialRunner]:
    return runners(OVERHAND, ["tracker.noise=0.002"])


@pytest.fixture(scope="module")
def sidehand() -> tuple[TrialRunner, TrialRunner]:
    return runners(SIDEHAND, [])


@pytest.fixture(scope="module")
def learned_sidehand(sidehand: tuple[TrialRunner, TrialRunner]) -> dict[str, float]:
    fast, _ = sidehand
    result = learn(fast.scenario, fast.tree, runner=fast)
    assert result.success
    return result.coefficients


def identical(a: object, b: object) -> bool:
    """Equal to the bit: floats by value (NaN equal to NaN), arrays elementwise with their
    shapes, tracks sample by sample."""
    if isinstance(a, Track) and isinstance(b, Track):
        return identical(a.time, b.time) and identical(dict(a.points), dict(b.points))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.shape == b.shape
                and np.array_equal(a, b, equal_nan=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(identical(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(identical(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def assert_identical(fast: TrialResult, slow: TrialResult) -> None:
    for f in dataclasses.fields(TrialResult):
        assert identical(getattr(fast, f.name), getattr(slow, f.name)), f.name


@pytest.mark.parametrize("learned", [False, True])
def test_overhand_trials_are_the_loops_to_the_bit(overhand, learned_overhand,
                                                  learned: bool) -> None:
    fast, slow = overhand
    values = learned_overhand.coefficients if learned else {}
    a, b = fast.run(values, seed=3, keep=True), slow.run(values, seed=3, keep=True)
    assert a.caught == learned and a.held == learned  # the untuned trial misses
    assert_identical(a, b)
    # most of the physics ran in C or was the previous trial's (a rollback runs a few twice)
    assert fast.steps_in_c + fast.steps_reused > 0.9 * (len(a.actual) - 1)
    assert slow.steps_in_c == slow.steps_reused == 0
    assert fast.steps_free == fast.steps_in_c  # nothing near a bar or the floor: no contact
    if learned:  # the chunk the catch is found in is short: fewer rolled than stepped
        assert fast.steps_in_c + fast.steps_reused < len(a.actual) - 1


def test_a_trial_starts_from_the_last_ones_release_only_when_it_is_the_same(
        learned_overhand) -> None:
    """The steps before the free hand's release are the same in every trial of a run: the
    C engine starts the next trial from there. A changed model starts afresh."""
    scenario, tree = load_scenario(OVERHAND, ["tracker.noise=0.002"])
    warm, cold = TrialRunner(scenario, tree), TrialRunner(scenario, tree)
    cold.reuse_prefix = False
    learned = learned_overhand.coefficients
    swing = {"r1": learned["r1"]}  # the leg swing's energy: the preliminary swing's one
    warm.run(swing, keep=True)  # coefficient, the same in both trials
    assert warm.steps_reused == 0
    a, b = warm.run(learned, seed=4, keep=True), cold.run(learned, seed=4, keep=True)
    release = round(warm.locomotion_start / warm.dt)
    assert warm.steps_reused == release and cold.steps_reused == 0
    assert warm.steps_in_c < cold.steps_in_c - release + 100
    assert_identical(a, b)
    for r in (warm, cold):
        r.model.actuator_gainprm[3, 0] *= 1.01
    a, b = warm.run(learned, seed=4), cold.run(learned, seed=4)
    assert warm.steps_reused == 0 and a.summary() == b.summary()


def test_a_sidehand_catch_is_the_loops_to_the_bit(sidehand, learned_sidehand) -> None:
    fast, slow = sidehand
    for values in ({}, learned_sidehand):
        a, b = fast.run(values, seed=1, keep=True), slow.run(values, seed=1, keep=True)
        assert_identical(a, b)
    assert a.caught and a.held and len(a.events) == 3  # free hand: open, close; rear: open


def test_near_misses_and_a_slip_are_the_loops(overhand, learned_overhand) -> None:
    """Coefficients around the learned ones (catches and misses), and a grip too weak to
    hold: its slip cuts a chunk at a held hand's load."""
    fast, slow = overhand
    rng = np.random.default_rng(7)
    base = learned_overhand.coefficients
    outcomes = set()
    for _ in range(4):
        values = {k: v * float(rng.uniform(0.95, 1.05)) for k, v in base.items()}
        a, b = fast.run(values, seed=2, keep=True), slow.run(values, seed=2, keep=True)
        assert_identical(a, b)
        outcomes.add(a.caught)
    weak_fast, weak_slow = runners(OVERHAND, ["grip.hold_force=120"])
    a, b = weak_fast.run(base, keep=True), weak_slow.run(base, keep=True)
    assert any(e[1] == "slip" for e in a.events)
    assert_identical(a, b)


@pytest.mark.parametrize("height", [1.3, 1.36])  # the feet on the floor; brushing it
def test_a_trial_with_contacts_is_the_loops(height: float) -> None:
    """On a ladder this low the feet touch the floor: the C engine's steps without collision
    detection stop where a contact is no longer ruled out, and the trial is the loop's."""
    fast, slow = runners(OVERHAND, [f"ladder.height={height}"])
    fast.reuse_prefix = False
    touching: list[int] = []
    mujoco.set_mjcb_control(lambda m, d: touching.append(d.ncon))
    try:
        b = slow.run(keep=True)
    finally:
        mujoco.set_mjcb_control(None)
    a = fast.run(keep=True)
    assert sum(n > 0 for n in touching) > 50
    assert 0 < fast.steps_free < fast.steps_in_c
    assert_identical(a, b)


@pytest.mark.parametrize("factor", [1000.0, 300.0])  # MuJoCo's warning; a joint too fast
def test_a_diverging_trial_is_the_loops(factor: float) -> None:
    fast, slow = runners(OVERHAND, [])
    for r in (fast, slow):
        r.model.actuator_gainprm[:, 0] *= factor
        r.model.actuator_biasprm[:, 1] *= factor
        r.model.actuator_forcerange[:] *= factor
    a, b = fast.run(keep=True), slow.run(keep=True)
    assert a.failure is not None and a.failure.startswith("simulation diverged at t=")
    assert_identical(a, b)


def test_a_clone_runs_on_its_own_model(overhand, learned_overhand) -> None:
    """A clone steps its own model and data, and starts from the state its original kept."""
    fast, slow = overhand
    fast.run({"r1": learned_overhand.coefficients["r1"]}, seed=3, keep=True)  # the same swing
    twin = fast.clone()
    assert twin.model is not fast.model and twin.data is not fast.data
    a = twin.run(learned_overhand.coefficients, seed=3, keep=True)
    assert twin.steps_reused == round(fast.locomotion_start / fast.dt)
    assert_identical(a, slow.run(learned_overhand.coefficients, seed=3, keep=True))
    assert a.caught


def test_an_unknown_engine_is_refused() -> None:
    scenario, tree = load_scenario(OVERHAND)
    with pytest.raises(ValueError, match="engine must be one of c, python"):
        TrialRunner(scenario, tree, engine="fortran")
