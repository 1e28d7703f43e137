"""Targets over a move's geometry: tables read bilinearly, resolved once into plain numbers."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from brachi.config import ConfigError, load_scenario
from brachi.config.models import LadderSpec, TargetsSpec
from brachi.learning.move_trials import move_scenario
from brachi.measure.targets import at_geometry, change_at, first_move, geometry, resolved

ROOT = Path(__file__).resolve().parents[2]
TODAY = {"d_hand": 0.019, "x_hand": 0.147, "g_cog": 0.648, "theta_body": 0.541,
         "theta_shld": -0.311, "x_neck": 0.221}  # over-hand's targets at 0.40 m, level


def spec() -> TargetsSpec:
    return TargetsSpec(gaps=[0.3, 0.4, 0.5], rises=[-0.08, 0.0, 0.08],
                       change={"g_cog": [[-1.0, 0.0, 1.0], [2.0, 0.0, 4.0], [5.0, 6.0, 7.0]]})


def test_a_table_is_read_at_its_nodes_bilinearly_between_and_held_outside() -> None:
    t = spec()
    assert change_at(t, "g_cog", 0.4, 0.0) == 0.0
    assert change_at(t, "g_cog", 0.3, 0.08) == 1.0
    assert change_at(t, "g_cog", 0.35, 0.0) == pytest.approx(0.0)
    assert change_at(t, "g_cog", 0.45, 0.04) == pytest.approx((0 + 4 + 6 + 7) / 4)
    assert change_at(t, "g_cog", 0.45, -0.02) == pytest.approx(
        0.75 * (0.5 * 0 + 0.5 * 6) + 0.25 * (0.5 * 2 + 0.5 * 5))
    assert change_at(t, "g_cog", 0.9, 0.2) == 7.0  # held at the nearest covered geometry
    assert change_at(t, "g_cog", 0.1, -0.2) == -1.0
    assert change_at(t, "x_hand", 0.45, 0.04) == 0.0  # no table: no change


def test_a_table_of_the_wrong_shape_is_refused() -> None:
    with pytest.raises(ValidationError, match="2 rows for 3 gaps"):
        TargetsSpec(gaps=[0.3, 0.4, 0.5], rises=[0.0], change={"g": [[0.0], [0.0]]})
    with pytest.raises(ValidationError, match="change.g.1: 1 values for 2 rises"):
        TargetsSpec(gaps=[0.3, 0.4], rises=[0.0, 0.1], change={"g": [[0.0, 0.0], [0.0]]})
    with pytest.raises(ValidationError, match="gaps.1: the nodes must increase"):
        TargetsSpec(gaps=[0.4, 0.3], rises=[0.0], change={})


def test_a_change_of_an_index_the_scenario_lacks_is_an_error_at_its_line(tmp_path) -> None:
    text = (ROOT / "scenarios" / "overhand.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    table = "\n    g_cog:\n      - ["
    assert text.count(table) == 1
    bad.write_text(text.replace("../behaviours/", str(ROOT / "behaviours") + "/").replace(
        table, table.replace("g_cog", "g_cgo")))
    with pytest.raises(ConfigError) as info:
        load_scenario(bad)
    line = bad.read_text().splitlines().index("    g_cgo:") + 1
    assert [str(p) for p in info.value.problems] == [
        f"{bad}:{line}:5: targets.change.g_cgo: no index 'g_cgo' in `indices` to change the "
        "target of (did you mean 'g_cog'?)"]


@pytest.mark.parametrize("name", ["overhand", "random_ladders"])
def test_at_the_design_geometry_the_targets_are_today_s(name: str) -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    assert scenario.targets is not None
    assert resolved(at_geometry(scenario, 0.40, 0.0)) == TODAY
    assert resolved(first_move(scenario)) == TODAY  # its ladder's first move is 0.40 m, level


def test_side_hand_s_targets_at_its_design_geometry_are_its_own() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "sidehand.yaml")
    assert resolved(at_geometry(scenario, 0.40, 0.0)) == {
        "d_hand": 0.015, "x_hand": 0.223, "g_cog": 0.665, "theta_body": -0.144,
        "theta_shld": -1.088, "x_neck": 0.349, "v_hand": 0.2}


def test_a_target_moves_with_the_geometry_as_its_table_says() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    table = scenario.targets
    for gap, rise in [(0.30, -0.08), (0.50, 0.08), (0.42, 0.02), (0.34, -0.05)]:
        here = resolved(at_geometry(scenario, gap, rise))
        for name, value in here.items():
            assert value == pytest.approx(TODAY[name] + change_at(table, name, gap, rise))
        assert here["d_hand"] == TODAY["d_hand"]  # the jaw's depth at every geometry
    # the hand reaches further along x and the body turns more on a longer gap
    wide, narrow = (resolved(at_geometry(scenario, g, 0.0)) for g in (0.50, 0.30))
    assert wide["x_hand"] > TODAY["x_hand"] > narrow["x_hand"]
    assert wide["theta_shld"] < TODAY["theta_shld"] < narrow["theta_shld"]


def test_a_resolved_scenario_has_plain_targets_and_resolves_to_itself() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    once = at_geometry(scenario, 0.46, 0.04)
    assert once.targets is None and at_geometry(once, 0.30, 0.0) == once
    assert first_move(once) == once
    with pytest.raises(ValueError, match="not resolved"):
        resolved(scenario)


def test_a_ladder_s_first_move_sets_its_geometry() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "overhand.yaml")
    scenario = scenario.model_copy(update={"ladder": LadderSpec(
        bars=[{"y": 0, "z": 2.0}, {"y": 0.46, "z": 2.04}], start=0, target=1)})
    assert geometry(scenario.ladder, 0, 1) == (0.46, 0.04)
    assert resolved(first_move(scenario)) == resolved(at_geometry(scenario, 0.46, 0.04))


def test_later_moves_take_the_continuous_targets() -> None:
    scenario, _ = load_scenario(ROOT / "scenarios" / "random_ladders.yaml")
    later = move_scenario(scenario)
    assert later.targets == scenario.continuous.targets
    assert set(later.indices) == set(scenario.continuous.indices)
    plain, _ = load_scenario(ROOT / "scenarios" / "continuous.yaml")
    assert plain.targets is None and move_scenario(plain).targets is None
