"""Random ladders: seeded, within their envelope, validated like every ladder."""

from __future__ import annotations

from pathlib import Path

import pytest

from brachi.config import load_ladder
from brachi.config.ladder import LadderSpec
from brachi.config.random_ladder import ladder_yaml, random_ladder


def test_the_same_seed_gives_the_same_ladder_and_another_seed_another() -> None:
    assert random_ladder(3) == random_ladder(3)
    assert random_ladder(3).axes != random_ladder(4).axes
    assert isinstance(random_ladder(0), LadderSpec)


@pytest.mark.parametrize("seed", range(20))
def test_every_bar_lies_in_the_envelope(seed: int) -> None:
    ladder = random_ladder(seed, bars=12, gaps=(0.30, 0.50), rise=0.08, band=0.08)
    axes = ladder.axes
    assert ladder.count == 12 and axes[0] == (0.0, 2.0)
    assert (ladder.start, ladder.target) == (0, 1)
    for i in range(1, 12):
        assert 0.30 <= ladder.gap(i) <= 0.50
        assert abs(ladder.rise(i)) <= 0.08 + 1e-9
        assert abs(axes[i][1] - 2.0) <= 0.08 + 1e-9
        assert all(round(v, 3) == v for v in axes[i])  # to the mm


def test_the_draws_are_the_generator_s_in_order() -> None:
    """Gap before rise, bar after bar, from numpy's default generator seeded with the seed."""
    import numpy as np

    rng = np.random.default_rng(7)
    gap = rng.uniform(0.30, 0.50)
    rise = rng.uniform(-0.08, 0.08)
    ladder = random_ladder(7)
    assert ladder.axes[1] == (round(gap, 3), round(2.0 + rise, 3))


def test_the_band_narrows_the_rise_near_its_edge() -> None:
    ladder = random_ladder(1, bars=40, rise=0.08, band=0.02)
    assert all(abs(z - 2.0) <= 0.02 + 1e-9 for _, z in ladder.axes)
    assert max(abs(ladder.rise(i)) for i in range(1, 40)) <= 0.04 + 1e-9


@pytest.mark.parametrize("kwargs, message", [
    ({"seed": -1}, "seed: a whole number >= 0"),
    ({"seed": 1.5}, "seed: a whole number"),
    ({"seed": True}, "seed: a whole number"),
    ({"seed": 0, "bars": 1}, "bars: a whole number of bars from 2 to 64"),
    ({"seed": 0, "bars": 65}, "bars: a whole number of bars from 2 to 64"),
    ({"seed": 0, "gaps": (0.5, 0.3)}, "must have low <= high"),
    ({"seed": 0, "gaps": (0.1, 0.3)}, "within 0.2-1 m"),
    ({"seed": 0, "gaps": (0.3,)}, "gaps: \\(low, high\\)"),
    ({"seed": 0, "gaps": (0.3, float("nan"))}, "gaps\\[1\\]: a finite number"),
    ({"seed": 0, "rise": -0.01}, "at least 0"),
    ({"seed": 0, "height": 1.25}, "must lie above 1.2"),
    ({"seed": 0, "height": "2"}, "height: a finite number"),
])
def test_bad_arguments_are_a_clear_error(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        random_ladder(**kwargs)


def test_the_ladder_file_reads_back_as_the_ladder(tmp_path: Path) -> None:
    out = tmp_path / "ladder.yaml"
    out.write_text(ladder_yaml(random_ladder(5, bars=6), "a comment\nof two lines"))
    assert load_ladder(out) == random_ladder(5, bars=6)
    text = ladder_yaml(random_ladder(5, bars=3))
    assert text.startswith("ladder:\n  bars:\n    - {y: 0.000, z: 2.000}\n")
