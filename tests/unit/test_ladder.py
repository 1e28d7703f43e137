"""Ladders as data: the uniform form, bar by bar, what is refused; picking learned moves."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from brachi.config import ConfigError, load_ladder, load_scenario
from brachi.config.models import LadderSpec
from brachi.learning.moves import plan_for

ROOT = Path(__file__).resolve().parents[2]


def test_the_uniform_form_means_its_expansion() -> None:
    uniform = LadderSpec(spacing=0.42, height=2.1, count=4, start=1, target=2)
    bars = uniform.expanded()
    assert bars.bars is not None and bars.axes == uniform.axes
    assert [bars.gap(i) for i in range(1, 4)] == [0.42] * 3
    assert (bars.count, bars.start, bars.target) == (4, 1, 2)
    assert LadderSpec.model_validate(bars.model_dump()) == bars  # one form in a dump
    assert "spacing" not in bars.model_dump() and "bars" not in uniform.model_dump()


def test_gaps_and_rises_of_a_ladder_bar_by_bar() -> None:
    ladder = LadderSpec(bars=[{"y": 0, "z": 2}, {"y": 0.4, "z": 2.05}, {"y": 0.75, "z": 1.98}])
    assert ladder.count == 3
    assert (ladder.gap(1), ladder.rise(1)) == (0.4, 0.05)
    assert (ladder.gap(2), ladder.rise(2)) == (0.35, -0.07)
    assert ladder.first(2).axes == ladder.axes[:2]


@pytest.mark.parametrize("data, message", [
    ({"bars": [{"y": 0, "z": 2}]}, "at least 2"),
    ({"bars": [{"y": 0, "z": 2}, {"y": 1.2, "z": 2}]}, "gap from bar 0 is 1.2 m, outside"),
    ({"bars": [{"y": 0, "z": 2}, {"y": 0.1, "z": 2}]}, "outside 0.2-1 m"),
    ({"bars": [{"y": 0.4, "z": 2}, {"y": 0.0, "z": 2}]}, "y must increase"),
    ({"bars": [{"y": 0, "z": 2}, {"y": 0.4, "z": -0.3}]}, "greater than 1.2"),
    ({"bars": [{"y": 0, "z": 2}, {"y": 0.4, "z": 2}], "spacing": 0.4}, "not both"),
    ({"bars": [{"y": 0, "z": 2}, {"y": 0.4, "z": 2}], "target": 2}, "does not exist"),
])
def test_a_bad_ladder_is_refused(data: dict, message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        LadderSpec.model_validate(data)


def test_a_ladder_file_is_read_for_its_ladder_alone(tmp_path: Path) -> None:
    ladder = load_ladder(ROOT / "scenarios" / "ladders" / "irregular-b.yaml")
    assert ladder.count == 10 and max(abs(ladder.rise(i)) for i in range(1, 10)) <= 0.08
    bad = tmp_path / "bad.yaml"
    bad.write_text("ladder:\n  bars:\n    - {y: 0, z: 2}\n    - {y: 1.3, z: 2}\n")
    with pytest.raises(ConfigError) as info:
        load_ladder(bad)
    assert str(info.value.problems[0]).startswith(f"{bad}:4:")


def test_the_shipped_irregular_ladder_is_what_it_says() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "irregular.yaml")
    ladder = scenario.ladder
    gaps = [ladder.gap(i) for i in range(1, ladder.count)]
    rises = [ladder.rise(i) for i in range(1, ladder.count)]
    assert ladder.count >= 10 and min(gaps) >= 0.32 and max(gaps) <= 0.50
    assert max(abs(r) for r in rises) <= 0.08 and len(set(gaps)) > 3
    assert scenario.continuous.moves == ladder.count - 1
    long, _ = load_scenario(ROOT / "scenarios" / "long.yaml")
    assert long.ladder.count >= 31 and long.continuous.moves >= 30


def _learned(move: int, hand: str, gap: float, rise: float, value: float) -> dict:
    return {"move": move, "free_hand": hand, "gap": gap, "rise": rise, "success": True,
            "coefficients": {"r3": value}}


def test_a_replay_takes_each_moves_own_or_the_nearest_learned_move() -> None:
    axes = [(0.0, 2.0), (0.4, 2.0), (0.78, 2.04), (1.22, 2.0), (1.6, 2.0)]
    learned = [_learned(1, "right", 0.38, 0.04, 1.1), _learned(2, "left", 0.44, -0.04, 1.2)]
    plan, source = plan_for(axes, 0, {"r3": 1.0}, learned, "left")
    assert source == [0, 1, 2, 1]  # move 3 (right, gap 0.38, rise 0): the right-handed one
    assert [p["r3"] for p in plan] == [1.0, 1.1, 1.2, 1.1]
    plan, source = plan_for(axes, 0, {"r3": 1.0}, [], "left")
    assert source == [0, 0, 0, 0]  # nothing learned after the first: the first carries
