"""A later move is "learned" only when its held catch has every index within tolerance."""

from __future__ import annotations

from types import SimpleNamespace

from brachi.learning.move_record import move_record
from brachi.learning.moves import MovesResult
from brachi.learning.session import LearnResult
from brachi.learning.verdicts import move_outcome, move_verdict, outside_note


def _trial(index: int, held: bool, within: dict[str, bool], cost: float) -> dict:
    nothing = dict.fromkeys(("release_time", "closest_approach", "approach_speed",
                             "approach_misalignment", "catch_work", "catch_peak_force",
                             "failure"))
    return {"index": index, "step": 1, "role": "current" if index == 0 else "probe",
            "fingerprint": "continuous/0123456789abcdef",
            "coefficients": {"r1": 1.0}, "performance": dict.fromkeys(within, 0.0),
            "error": dict.fromkeys(within, 0.0), "caught": held, "held": held,
            "within_tolerance": within, "cost": cost, "catch_time": 1.0 if held else None,
            "bar_to_bar": 1.2 if held else None, "peak_joint_speed": {}, "peak_torque": {},
            **nothing}


def _attempt(trials: list[dict], success: bool, first: int | None) -> LearnResult:
    return LearnResult(success=success, steps=1, n_trials=len(trials),
                       coefficients={"r1": 1.0}, trials=trials, first_success=first)


START = SimpleNamespace(free_hand="r")  # a MoveStart's hand


def test_a_held_catch_outside_a_tolerance_is_recorded_as_such() -> None:
    trials = [_trial(0, False, {"d_hand": False, "x_hand": True}, 3.0),
              _trial(1, True, {"d_hand": False, "x_hand": True}, 1.5)]
    record = move_record(1, START, 1, 0.4, 0.0, [(0, "the move before", _attempt(trials, True, 1))])
    assert record["success"] and record["catch_trial"] == 1 and record["catch_cost"] == 1.5
    assert record["within_tolerance"] is False and record["outside_tolerance"] == ["d_hand"]
    assert move_verdict(record) == "caught and held"
    assert outside_note(record) == ("not learned: d_hand outside tolerance at the catch "
                                    "(cost 1.50)")
    assert move_outcome(record).startswith("caught and held, not learned: d_hand")


def test_the_catching_trial_of_a_retry_is_found_among_every_attempts_trials() -> None:
    failed = _attempt([_trial(0, False, {"d_hand": False}, 2.0)], False, None)
    caught = _attempt([_trial(0, False, {"d_hand": False}, 2.0),
                       _trial(1, True, {"d_hand": True}, 0.5)], True, 1)
    record = move_record(2, START, 2, 0.4, 0.0, [(1, "the move before", failed),
                                             (0, "the first move", caught)])
    assert record["catch_trial"] == 2 and record["within_tolerance"]
    assert record["outside_tolerance"] == [] and move_outcome(record) == "learned"


def test_a_move_not_caught_is_neither_learned_nor_within_tolerance() -> None:
    record = move_record(1, START, 1, 0.4, 0.0, [
        (0, "the move before", _attempt([_trial(0, False, {"d_hand": True}, 0.1)], False, None))])
    assert not record["within_tolerance"] and record["catch_trial"] is None
    assert move_outcome(record) == "not learned" and outside_note(record) == ""


def test_the_outcome_counts_caught_moves_apart_from_learned_ones() -> None:
    def move(k: int, within: bool, outside: list[str]) -> dict:
        return {"move": k, "success": True, "within_tolerance": within,
                "outside_tolerance": outside}

    mixed = MovesResult([move(1, True, []), move(2, False, ["d_hand", "v_hand"])])
    assert (mixed.caught, mixed.learned) == (2, 1)
    assert mixed.outcome() == ("2 later moves caught and held; 1 of them learned (every index "
                               "within its tolerance), 1 held outside it (move 2: d_hand, "
                               "v_hand)")
    assert MovesResult([move(1, True, [])]).outcome() == (
        "1 later move learned, every index within its tolerance")


def test_a_record_from_before_within_tolerance_was_kept_claims_no_learning() -> None:
    old = {"move": 1, "success": True}
    assert move_verdict(old) == "caught and held" and move_outcome(old) == "caught and held"
