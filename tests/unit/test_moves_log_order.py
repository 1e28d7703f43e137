"""moves.jsonl's order, as `brachi learn --resume` reads it: each move's attempts in turn, and
a backtrack's (the move before learned again after the move's attempts, then the move again
from there) too; any other order is refused."""

from __future__ import annotations

import pytest

from brachi.config.errors import ConfigError
from brachi.runs.trials import MovesLog, _next


def lines(*keys: tuple[int, int, int]) -> list[dict]:
    return [{"move": m, "attempt": a, "index": i} for m, a, i in keys]


BACKTRACK = lines((1, 1, 0), (1, 1, 1), (2, 1, 0), (2, 2, 0), (2, 2, 1), (1, 2, 0), (1, 2, 1),
                  (2, 3, 0), (1, 3, 0), (2, 4, 0), (3, 1, 0))


def test_a_backtracks_order_reads_in_turn() -> None:
    for n, entry in enumerate(BACKTRACK):
        assert _next(BACKTRACK[:n], entry) == entry["index"], entry


@pytest.mark.parametrize("entry", [
    {"move": 1, "attempt": 1},  # an attempt again
    {"move": 1, "attempt": 3},  # an attempt skipped
    {"move": 4, "attempt": 1},  # a move past the next
    {"move": 0, "attempt": 1},
])
def test_any_other_order_is_refused(entry: dict) -> None:
    before = lines((1, 1, 0), (2, 1, 0), (2, 1, 1))
    assert _next(before, {**entry, "index": 0}) is None


def recorded_log(tmp_path, *keys: tuple[int, int]) -> MovesLog:
    log = MovesLog(tmp_path)
    log.start([{"move": m, "attempt": a, "index": 0} for m, a in keys])
    return log


def test_a_new_trial_after_every_recorded_attempt_is_written(tmp_path) -> None:
    # a backtrack: move 1 learned again after move 2's attempts
    log = recorded_log(tmp_path, (1, 1), (2, 1), (2, 2))
    for move, attempt in ((1, 1), (2, 1), (2, 2)):
        log.attempt(move, attempt)
    log.attempt(1, 2).write({"index": 0})
    log.close()
    assert (tmp_path / "moves.jsonl").read_text().count("\n") == 4


def test_a_new_trial_before_a_recorded_attempt_is_reached_is_refused(tmp_path) -> None:
    log = recorded_log(tmp_path, (1, 1), (2, 1))
    log.attempt(1, 1)
    with pytest.raises(ConfigError, match="resuming went another way than the run"):
        log.attempt(1, 2).write({"index": 0})
    assert not (tmp_path / "moves.jsonl").exists()
