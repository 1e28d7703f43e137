"""`continuous.backtrack` under `catch_and_tolerance`: the move before's catch is within every
tolerance, so learning it again from that catch stops at its first trial, the same catch. A
backtrack must then start the move from another catch (the move before learned again from
another of its trials), never from the one it already failed from: from the same start the
move's learning is the same, trial for trial."""

from __future__ import annotations

from types import SimpleNamespace

from brachi.learning.backtrack import backtracked
from brachi.learning.moves import Learned

NAMES = ("r1", "r3")


def trial(index: int, r1: float, held: bool, within: bool, cost: float, r3: float = 1.0
          ) -> dict:
    return {"index": index, "coefficients": {"r1": r1, "r3": r3}, "held": held,
            "error": {"g_cog": r1 - 1.1},
            "within_tolerance": {"g_cog": within}, "cost": cost, "catch_time": 9.0,
            "bar_to_bar": 1.2}


class Trials:
    """Where each held trial leaves the robot: its r1, as the next move's start."""

    def __init__(self, trials: list[dict]) -> None:
        self.after = {t["coefficients"]["r1"]: f"after r1={t['coefficients']['r1']}"
                      for t in trials if t["held"]}

    def coefficients(self, values: dict | None = None) -> dict:
        return {"r1": 1.0, "r3": 1.0, **(values or {})}

    def merge(self, other: Trials) -> None:
        self.after = {**other.after, **self.after}

    def pace(self, coefficients: dict) -> dict:
        return {}

    def start_after(self, coefficients: dict) -> str:
        return self.after[coefficients["r1"]]


def learned(k: int, trials: list[dict], success: bool, start: str = "rest") -> Learned:
    catch = next((t for t in trials if t["held"] and all(t["within_tolerance"].values())),
                 None)
    result = SimpleNamespace(success=success, trials=trials,
                             coefficients=dict(catch["coefficients"]) if catch else {})
    record = {"move": k, "trials": trials, "n_trials": len(trials), "notes": [],
              "rail_events": 0, "coefficients": dict(result.coefficients),
              "catch_trial": catch["index"] if catch else None}
    return Learned(k, start, {}, [(k - 1, "the move before", result)], result, Trials(trials),
                   record)


class Session:
    """Move 1 learned into tolerance at r1 1.10 (its trial 2; trial 1, r1 1.05, held outside
    tolerance; trial 3 moved only r3, which changed nothing measured); move 2 is learned only
    from where r1 1.20 left the robot."""

    def __init__(self) -> None:
        cont = SimpleNamespace(success="catch_and_tolerance", backtrack=2, initial={})
        self.spec = SimpleNamespace(continuous=cont, learning=SimpleNamespace(
            coefficients=list(NAMES)))
        self.spec.model_copy = lambda update: self.spec
        cont.model_copy = lambda update: cont
        self.spec.learning.model_copy = lambda update: self.spec.learning
        self.calls: list[tuple[int, object, dict, str | None]] = []

    def learn_move(self, done, k, start, previous, first_all, jacobian, attempts=None,
                   spec=None, origin=None) -> Learned:
        self.calls.append((k, start, dict(previous), origin))
        base = sum(len(a[2].trials) for a in attempts or [])
        if k == 1:  # learned again: from r1 1.10 its first trial; from r1 1.05 to r1 1.20
            r1 = 1.10 if previous["r1"] == 1.10 else 1.20
            trials = [trial(base, r1, True, True, 0.1)]
            again = learned(1, [*sum((a[2].trials for a in attempts), []), *trials], True)
            again.attempts = [*attempts, (1, origin or "the move before",
                                          SimpleNamespace(trials=trials))]
            return again
        return learned(2, [trial(0, 0.9, False, False, 5.0)], start == "after r1=1.2")


def test_a_backtrack_starts_the_move_from_a_catch_it_has_not_failed_from() -> None:
    session = Session()
    before = learned(1, [trial(0, 1.0, False, False, 3.0), trial(1, 1.05, True, False, 1.0),
                         trial(2, 1.10, True, True, 0.2), trial(3, 1.10, True, True, 0.2, 1.2)],
                     True)
    before.record["catch_trial"] = 2
    records = [before.record]
    failed = learned(2, [trial(0, 0.9, False, False, 5.0)], False, start="after r1=1.1")

    move = backtracked(session, records, [before], failed, {}, None)

    starts = [(k, start, previous["r1"], origin) for k, start, previous, origin in session.calls]
    # learned again from its catch (the same catch, not taken), then from its held trial 1:
    # trial 3, alike in every index to the catch, is the same motion and not learned from
    assert starts[0][:3] == (1, "rest", 1.10) and starts[0][3] is None
    assert starts[1][:3] == (1, "rest", 1.05) and "trial 1" in starts[1][3]
    # ... and the move from where that learning's catch left the robot, not from r1 1.10
    assert starts[2][:3] == (2, "after r1=1.2", 1.20)
    assert move.result.success and records[-1]["coefficients"]["r1"] == 1.20
    assert all(start != "after r1=1.1" for k, start, _, _ in session.calls if k == 2)
