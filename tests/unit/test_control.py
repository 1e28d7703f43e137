"""Known-answer tests of brachi.control: splines and the trajectory equations (Eqs. 1, 2, 4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brachi.config.models import BehaviourTree
from brachi.control import (
    Primitive,
    SetPoints,
    amplitude,
    behaviour_primitive,
    behaviour_trajectory,
    coefficient_product,
    desired_trajectories,
    joint_sources,
    moved_onset,
    timing_warp,
)

# --------------------------------------------------------------------------- spline


def test_spline_passes_through_knots() -> None:
    t = np.array([0.0, 0.3, 0.7, 1.5])
    y = np.array([[0.0, 1.0], [0.5, -0.2], [0.1, 0.4], [0.9, 0.0]])
    prim = Primitive(t, y)
    np.testing.assert_allclose(prim(t), y, atol=1e-12)
    assert prim(0.3).shape == (2,)
    assert prim(np.zeros((4, 5))).shape == (4, 5, 2)


def test_spline_clamped_end_slopes_are_zero() -> None:
    prim = Primitive([0.0, 0.4, 1.0], [[0.0, 2.0], [1.0, -1.0], [0.3, 0.5]])
    np.testing.assert_allclose(prim.derivative([0.0, 1.0]), 0.0, atol=1e-12)
    h = 1e-7  # one-sided differences inside the knot range agree (error ~ y'' h / 2)
    np.testing.assert_allclose((prim(h) - prim(0.0)) / h, 0.0, atol=1e-5)
    np.testing.assert_allclose((prim(1.0) - prim(1.0 - h)) / h, 0.0, atol=1e-5)


def test_spline_holds_end_values_outside() -> None:
    prim = Primitive([1.0, 2.0, 3.0], [0.2, 1.0, -0.4])
    np.testing.assert_allclose(prim([-5.0, 0.0, 0.999]), 0.2)
    np.testing.assert_allclose(prim([3.001, 4.0, 100.0]), -0.4)
    np.testing.assert_allclose(prim.derivative([0.0, 3.5]), 0.0)


def test_spline_reproduces_cubic_with_zero_end_slopes() -> None:
    # y = 2 + 3 * (3x^2 - 2x^3), x = (t - 1) / 2: a cubic with zero slope at t = 1 and t = 3.
    def cubic(t: np.ndarray) -> np.ndarray:
        x = (t - 1.0) / 2.0
        return 2.0 + 3.0 * (3 * x**2 - 2 * x**3)

    knots = np.array([1.0, 1.4, 2.5, 3.0])
    prim = Primitive(knots, cubic(knots))
    grid = np.linspace(1.0, 3.0, 401)
    np.testing.assert_allclose(prim(grid), cubic(grid), atol=1e-12)


def test_two_knot_spline_is_smoothstep() -> None:
    prim = Primitive([0.0, 2.0], [1.0, 3.0])
    np.testing.assert_allclose(prim([0.5, 1.0, 1.5]), [1.3125, 2.0, 2.6875], atol=1e-12)


def test_baseline_is_straight_line_held_outside() -> None:
    prim = Primitive([1.0, 2.0, 5.0], [[0.0, 1.0], [3.0, 3.0], [2.0, -1.0]])
    np.testing.assert_allclose(prim.baseline(3.0), [1.0, 0.0])
    np.testing.assert_allclose(
        prim.baseline([0.0, 1.0, 5.0, 9.0]), [[0, 1], [0, 1], [2, -1], [2, -1]]
    )


@pytest.mark.parametrize(
    ("times", "values"),
    [([0.0, 1.0, 1.0], [0, 1, 2]), ([1.0, 0.0], [0, 1]), ([0.0], [0]), ([0, 1], [0, 1, 2])],
)
def test_spline_rejects_bad_knots(times: list[float], values: list[float]) -> None:
    with pytest.raises(ValueError):
        Primitive(times, values)


# --------------------------------------------------------------------------- Eq. 1


def test_eq1_amplitude_known_points() -> None:
    yhat = np.array([2.0, -1.0, 0.5])
    b = np.array([1.0, 0.0, 0.5])
    np.testing.assert_allclose(amplitude(yhat, b, 1.0), yhat)
    np.testing.assert_allclose(amplitude(yhat, b, 0.0), b)
    np.testing.assert_allclose(amplitude(yhat, b, 2.0), [3.0, -2.0, 0.5])


# --------------------------------------------------------------------------- Eq. 2

T0, T1, TAU = 1.0, 3.0, 1.5


def test_eq2_tk_one_is_identity() -> None:
    t = np.linspace(-1.0, 5.0, 1201)
    np.testing.assert_allclose(timing_warp(t, T0, T1, TAU, 1.0), t, atol=1e-12)


@pytest.mark.parametrize(("tk", "moved"), [(2.0, 2.0), (0.5, 1.25), (3.0, 2.5)])
def test_eq2_onset_lands_where_stated(tk: float, moved: float) -> None:
    # s = t0 + tk * (tau - t0): u(s) = tau, the primitive's onset moment happens at s.
    assert moved_onset(T0, T1, TAU, tk) == pytest.approx((TAU, moved))
    assert float(timing_warp(moved, T0, T1, TAU, tk)) == pytest.approx(TAU)


def test_eq2_moved_onset_is_clamped() -> None:
    margin = 0.02 * (T1 - T0)
    assert moved_onset(T0, T1, TAU, 100.0)[1] == pytest.approx(T1 - margin)
    assert moved_onset(T0, T1, TAU, 1e-6)[1] == pytest.approx(T0 + margin)
    assert float(timing_warp(T1 - margin, T0, T1, TAU, 100.0)) == pytest.approx(TAU)
    # an onset outside the window is clamped too, so tk = 1 stays the identity
    assert moved_onset(T0, T1, 10.0, 1.0) == pytest.approx((T1 - margin, T1 - margin))


@pytest.mark.parametrize("tk", [0.01, 0.5, 0.9, 1.3, 2.0, 50.0])
def test_eq2_window_ends_fixed_and_monotone(tk: float) -> None:
    assert timing_warp([T0, T1], T0, T1, TAU, tk) == pytest.approx([T0, T1])
    outside = np.array([-2.0, 0.0, 0.999, 3.001, 7.0])
    np.testing.assert_allclose(timing_warp(outside, T0, T1, TAU, tk), outside)
    grid = np.linspace(0.0, 4.0, 4001)
    u = timing_warp(grid, T0, T1, TAU, tk)
    assert np.all(np.diff(u) > 0)


@pytest.mark.parametrize("tk", [0.0, -1.0, float("nan")])
def test_eq2_rejects_non_positive_tk(tk: float) -> None:
    with pytest.raises(ValueError):
        timing_warp([1.5], T0, T1, TAU, tk)


@pytest.mark.parametrize("tk", [0.3, 1.0, 1.7, 20.0])
def test_eq2_trajectory_is_continuous(tk: float) -> None:
    tree = _tree()
    beh = tree.coordinators["swing"].behaviours["leg swing"]
    window = tree.windows()["swing"]  # (0, 1)
    channels = ["pitch"]
    prim = behaviour_primitive(beh, channels)
    dt = 1e-4
    grid = np.arange(-0.2, 1.3, dt)
    y = behaviour_trajectory(beh, channels, window, {"t_leg": tk}, grid)[:, 0]
    # slope bound: max |y'| of the spline times the steepest part of the warp
    tau, s = moved_onset(*window, window[0] + beh.onset_time, tk)
    warp_slope = max((tau - window[0]) / (s - window[0]), (window[1] - tau) / (window[1] - s))
    fine = np.linspace(prim.start, prim.end, 20001)
    max_slope = np.abs(prim.derivative(fine)).max()
    assert np.abs(np.diff(y)).max() <= max_slope * warp_slope * dt * (1 + 1e-6) + 1e-12


def test_eq2_moves_the_primitive_in_time() -> None:
    tree = _tree()
    beh = tree.coordinators["swing"].behaviours["leg swing"]
    prim = behaviour_primitive(beh, ["pitch"])
    assert beh.onset_time == pytest.approx(0.6)  # middle of knots 0 and 1.2
    # tk = 1.5 moves the onset moment from 0.6 s to 0.9 s; base line moves with it
    out = behaviour_trajectory(beh, ["pitch"], (0.0, 1.0), {"t_leg": 1.5}, [0.9, 0.0, 1.0])
    np.testing.assert_allclose(out[:, 0], prim([0.6, 0.0, 1.0])[:, 0], atol=1e-12)


# --------------------------------------------------------------------------- Eq. 4


def test_eq4_product() -> None:
    coeffs = {"r1": 2.0, "r2": 1.5, "r3": -0.5}
    assert coefficient_product(["r1", "r2", "r3"], coeffs) == pytest.approx(-1.5)
    assert coefficient_product([], coeffs) == 1.0
    assert coefficient_product(["r1", "missing"], coeffs) == pytest.approx(2.0)


# --------------------------------------------------------------------------- the tree

LEG_KNOTS = [{"t": 0.0, "pitch": 0.0}, {"t": 0.5, "pitch": 0.8}, {"t": 1.2, "pitch": 0.2}]
ELBOW_KNOTS = [{"t": 0.0, "elbow": 0.3}, {"t": 0.6, "elbow": 1.5}, {"t": 1.5, "elbow": 1.0}]


def _tree(first_start: float = 0.0) -> BehaviourTree:
    return BehaviourTree.model_validate(
        {
            "name": "tiny",
            "posture": {"elbow_l": 0.3, "knee_l": 0.1},
            "joint_groups": {
                "legs": {"pitch": ["hip_pitch_l", "hip_pitch_r"]},
                "arm": {"elbow": ["elbow_l"]},
            },
            "coordinators": {
                "swing": {
                    "start": first_start,
                    "behaviours": {
                        "leg swing": {
                            "group": "legs",
                            "knots": LEG_KNOTS,
                            "amplitude": ["r_leg"],
                            "timing": "t_leg",
                        }
                    },
                },
                "reach": {
                    "start": 1.0,
                    "behaviours": {
                        "arm reach": {
                            "group": "arm",
                            "knots": ELBOW_KNOTS,
                            "amplitude": ["r_arm", "r_leg"],
                        }
                    },
                },
            },
            "end": 2.0,
        }
    )


JOINTS = ["hip_pitch_l", "hip_pitch_r", "elbow_l", "knee_l", "ankle_roll_l"]
LEG = Primitive([k["t"] for k in LEG_KNOTS], [k["pitch"] for k in LEG_KNOTS])
ELBOW = Primitive([k["t"] for k in ELBOW_KNOTS], [k["elbow"] for k in ELBOW_KNOTS])


def test_channel_values_land_on_every_joint_of_channel() -> None:
    t = np.array([0.0, 0.25, 0.5, 0.8])
    out = desired_trajectories(_tree(), JOINTS, {}, t)
    assert out.shape == (4, 5)
    np.testing.assert_allclose(out[:, 0], LEG(t), atol=1e-12)
    np.testing.assert_allclose(out[:, 1], LEG(t), atol=1e-12)
    assert out[2, 0] == pytest.approx(0.8)


def test_undriven_joints_hold_posture() -> None:
    t = np.linspace(0.0, 3.0, 31)
    out = desired_trajectories(_tree(), JOINTS, {}, t)
    np.testing.assert_allclose(out[:, 3], 0.1)  # knee_l: posture
    np.testing.assert_allclose(out[:, 4], 0.0)  # ankle_roll_l: no posture entry
    np.testing.assert_allclose(out[t < 1.0, 2], 0.3)  # elbow_l before the reach starts


def test_before_first_coordinator_everything_holds_posture() -> None:
    out = desired_trajectories(_tree(first_start=0.5), JOINTS, {}, [0.0, 0.49])
    np.testing.assert_allclose(out, [[0.0, 0.0, 0.3, 0.1, 0.0]] * 2)


def test_hand_off_holds_last_value() -> None:
    # the leg swing's window ends at 1.0 s, before its last knot (1.2 s): the legs then hold
    # the value they had at 1.0 s for the rest of the trial
    t = np.array([0.999999, 1.0, 1.3, 1.99, 2.0, 3.0])
    out = desired_trajectories(_tree(), JOINTS, {}, t)
    held = float(LEG(1.0))
    assert held != pytest.approx(0.2)
    np.testing.assert_allclose(out[1:, 0], held, atol=1e-12)
    np.testing.assert_allclose(out[1:, 1], held, atol=1e-12)
    assert out[0, 0] == pytest.approx(held, abs=1e-5)
    # the reach drives the elbow from 1.0 s, relative to its start; after end (2.0 s) the
    # elbow keeps its value at 2.0 s (primitive time 1.0 s, before its last knot)
    np.testing.assert_allclose(out[1:5, 2], ELBOW(t[1:5] - 1.0), atol=1e-12)
    assert out[5, 2] == pytest.approx(float(ELBOW(1.0)))


def test_coefficients_scale_amplitude_as_eq1() -> None:
    t = np.array([0.25, 0.5, 0.9, 1.0, 1.6])
    coeffs = {"r_leg": 2.0, "r_arm": 0.25}
    out = desired_trajectories(_tree(), JOINTS, coeffs, t)
    leg_t = np.minimum(t, 1.0)  # the legs hold their 1.0 s value afterwards
    np.testing.assert_allclose(
        out[:, 0], 2.0 * (LEG(leg_t) - LEG.baseline(leg_t)) + LEG.baseline(leg_t)
    )
    # Eq. 4: the elbow's r = r_arm * r_leg = 0.5
    s = t[3:] - 1.0
    np.testing.assert_allclose(out[3:, 2], 0.5 * (ELBOW(s) - ELBOW.baseline(s)) + ELBOW.baseline(s))
    r0 = desired_trajectories(_tree(), JOINTS, {"r_leg": 0.0}, t)
    np.testing.assert_allclose(r0[:, 0], LEG.baseline(leg_t))


def test_timing_coefficient_in_tree() -> None:
    out = desired_trajectories(_tree(), JOINTS, {"t_leg": 1.5}, [0.9])
    assert out[0, 0] == pytest.approx(float(LEG(0.6)))
    with pytest.raises(ValueError):
        desired_trajectories(_tree(), JOINTS, {"t_leg": 0.0}, [0.5])


def test_result_depends_only_on_inputs() -> None:
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 2.5, 251)
    perm = rng.permutation(t.size)
    a = desired_trajectories(_tree(), JOINTS, {"r_leg": 1.3}, t)
    b = desired_trajectories(_tree(), JOINTS, {"r_leg": 1.3}, t[perm])
    np.testing.assert_array_equal(a[perm], b)
    np.testing.assert_array_equal(a, desired_trajectories(_tree(), JOINTS, {"r_leg": 1.3}, t))
    assert desired_trajectories(_tree(), [], {}, t).shape == (251, 0)


def test_set_points_made_once_give_each_call_what_desired_trajectories_gives() -> None:
    """One `SetPoints` called with coefficients in turn: each result is the one-shot
    function's to the bit (nothing of one call leaks into the next), times in order (rows as
    a slice) or shuffled (rows as indices)."""
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 2.5, 251)
    for times in (t, t[rng.permutation(t.size)]):
        set_points = SetPoints(_tree(), JOINTS, times)
        for coeffs in ({"r_leg": 1.3}, {"t_leg": 0.7, "r_arm": 2.0}, {}, {"r_leg": 1.3}):
            np.testing.assert_array_equal(set_points(coeffs),
                                          desired_trajectories(_tree(), JOINTS, coeffs, times))
    assert set_points({"r_leg": 0.0}).shape == (251, 5)


def test_joint_driven_twice_in_one_coordinator_is_an_error() -> None:
    data = _tree().model_dump(by_alias=True)
    data["joint_groups"]["arm"] = {"elbow": ["elbow_l", "hip_pitch_l"]}
    data["coordinators"]["reach"]["behaviours"]["legs too"] = {"group": "legs", "knots": LEG_KNOTS}
    tree = BehaviourTree.model_validate(data)
    with pytest.raises(ValueError, match="hip_pitch_l"):
        desired_trajectories(tree, JOINTS, {}, [1.5])


def test_joint_sources() -> None:
    sources = joint_sources(_tree(), JOINTS)
    assert sources == {
        "hip_pitch_l": [("swing", "leg swing")],
        "hip_pitch_r": [("swing", "leg swing")],
        "elbow_l": [("reach", "arm reach")],
        "knee_l": [],
        "ankle_roll_l": [],
    }


def test_fast_enough_per_trial() -> None:
    joints = [f"j{i}" for i in range(20)]
    knots = [{"t": 0.5 * i, **{f"c{c}": 0.1 * ((i + c) % 3) for c in range(5)}} for i in range(5)]
    groups = {f"g{g}": {f"c{c}": [f"j{g * 5 + c}"] for c in range(5)} for g in range(4)}
    tree = BehaviourTree.model_validate(
        {
            "name": "big",
            "joint_groups": groups,
            "coordinators": {
                "a": {
                    "start": 0.0,
                    "behaviours": {
                        "b0": {"group": "g0", "knots": knots},
                        "b1": {"group": "g1", "knots": knots, "timing": "t1"},
                    },
                },
                "b": {
                    "start": 2.5,
                    "behaviours": {
                        "b2": {"group": "g2", "knots": knots},
                        "b3": {"group": "g3", "knots": knots, "amplitude": ["r"]},
                    },
                },
            },
            "end": 6.0,
        }
    )
    t = np.arange(3000) * 0.002
    out = desired_trajectories(tree, joints, {"t1": 1.2, "r": 0.8}, t)
    assert out.shape == (3000, 20)  # speed is measured in benchmarks/, not here


def test_a_timing_coefficient_moves_its_onset_only_within_its_range() -> None:
    from brachi.config import load_scenario
    from brachi.control import moved_onset, timing_range

    _, tree = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "overhand.yaml")
    low, high = timing_range(tree, "t3")  # leg stretch: onset 0.98 s into a 2 s window
    assert low == pytest.approx(0.04 / 0.98) and high == pytest.approx(1.96 / 0.98)
    t0, t1 = tree.windows()["locomotion"]
    onset = t0 + 0.98
    inside = [moved_onset(t0, t1, onset, tk)[1] for tk in (low, 1.0, high)]
    assert inside == sorted(inside) and len(set(inside)) == 3
    assert moved_onset(t0, t1, onset, high * 1.2)[1] == pytest.approx(inside[2])  # clamped
    assert moved_onset(t0, t1, onset, low / 2)[1] == pytest.approx(inside[0])
    assert timing_range(tree, "r3") == (0.0, float("inf"))  # no behaviour's timing
