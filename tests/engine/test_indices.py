"""The performance indices on synthetic tracks with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from brachi.config.models import IndexSpec
from brachi.measure.indices import errors, evaluate, grasp_moment, signed_angle, within_tolerance
from brachi.measure.tracking import Track

RATE = 60.0
BAR = (0.4, 0.0)  # (y, z) m of the target bar's axis
POINT = (0.05, 0.4, 0.0)  # (x, y, z) m: the target point on it
T = np.arange(121) / RATE  # 2 s of tracker samples


def spec(**kw) -> IndexSpec:
    kw.setdefault("target", 0.0)
    kw.setdefault("tolerance", 0.01)
    return IndexSpec(**kw)


def constant(p) -> np.ndarray:
    return np.tile(np.asarray(p, dtype=float), (T.size, 1))


def hand_on_a_line(t_star: float = 0.75, d0: float = 0.03, speed: float = 0.8) -> np.ndarray:
    """A hand on a straight line in the yz plane passing d0 m from the bar axis at t_star s,
    while drifting along x as x = 0.05 + 0.1 (t - 1)."""
    direction = np.array([0.6, 0.8])  # unit, in (y, z)
    normal = np.array([-0.8, 0.6])
    yz = np.asarray(BAR) + d0 * normal + np.outer(speed * (T - t_star), direction)
    x = 0.05 + 0.1 * (T - 1.0)
    return np.column_stack([x, yz])


def track(**points) -> Track:
    return Track(time=T, points=points)


def run(specs, tr, window=(0.0, 2.0), grasp=1.0):
    return evaluate(specs, tr, window, grasp, BAR, POINT)


# --------------------------------------------------------------------------- min_distance


def test_min_distance_yz_of_a_hand_on_a_line_is_the_analytic_one():
    tr = track(hand_l=hand_on_a_line(t_star=0.75, d0=0.03))
    d = run({"d": spec(kind="min_distance", of="hand_l", to="target_bar", axes="yz")}, tr)["d"]
    assert d == pytest.approx(0.03, abs=1e-12)


def test_min_distance_clipped_by_the_window_is_at_its_edge():
    tr = track(hand_l=hand_on_a_line(t_star=0.75, d0=0.03, speed=0.8))
    specs = {"d": spec(kind="min_distance", of="hand_l", to="target_bar", axes="yz")}
    # the window ends 0.25 s before the closest approach: d = sqrt(d0^2 + (v * 0.25)^2)
    d = run(specs, tr, window=(0.0, 0.5))["d"]
    assert d == pytest.approx(math.hypot(0.03, 0.8 * 0.25), abs=1e-12)
    # a window between two samples still includes its inclusive ends
    d = run(specs, tr, window=(1.0, 1.0))["d"]
    assert d == pytest.approx(math.hypot(0.03, 0.8 * 0.25), abs=1e-12)


def test_min_distance_with_no_sample_in_the_window_is_an_error():
    tr = track(hand_l=hand_on_a_line())
    with pytest.raises(ValueError, match="window"):
        run({"d": spec(kind="min_distance", of="hand_l")}, tr, window=(0.501, 0.51))


def test_min_distance_along_x_to_the_target_point():
    hand = hand_on_a_line()
    hand[:, 0] = 0.05 + 0.02 + (T - 1.2) ** 2  # nearest in x at 1.2 s (sample 72): 0.02 m
    tr = track(hand_l=hand)
    specs = {
        "x_point": spec(kind="min_distance", of="hand_l", to="target_point", axes="x"),
        # along x the bar has no coordinate: the target point's x stands in
        "x_bar": spec(kind="min_distance", of="hand_l", to="target_bar", axes="x"),
    }
    assert run(specs, tr) == pytest.approx({"x_point": 0.02, "x_bar": 0.02}, abs=1e-12)


def test_min_distance_xyz_to_the_point_and_to_the_bar():
    tr = track(p=constant([0.05 + 0.03, 0.4 + 0.04, 0.12]))
    specs = {
        "point": spec(kind="min_distance", of="p", to="target_point", axes="xyz"),
        "bar": spec(kind="min_distance", of="p", to="target_bar", axes="xyz"),
        "xz": spec(kind="min_distance", of="p", to="target_point", axes="xz"),
        "y": spec(kind="min_distance", of="p", to="target_bar", axes="y"),
    }
    got = run(specs, tr)
    assert got["point"] == pytest.approx(0.13)  # 3-4-12 -> 13
    assert got["bar"] == pytest.approx(0.13)  # bar axis at (y, z) = (0.4, 0), x from the point
    assert got["xz"] == pytest.approx(math.hypot(0.03, 0.12))
    assert got["y"] == pytest.approx(0.04)


def test_cog_distance_to_the_bar_uses_the_cog_point():
    cog = constant([0.0, 0.4, -0.5])
    cog[:, 2] += 0.2 * np.sin(np.pi * T)  # closest (-0.3 m below the bar) at t = 0.5 s
    tr = track(cog=cog, com=constant([0, 0.4, -9.0]))
    got = run(
        {
            "g": spec(kind="min_distance", of="cog", to="target_bar", axes="yz"),
            "g_true": spec(kind="min_distance", of="com", to="target_bar", axes="yz"),
        },
        tr,
    )
    assert got == pytest.approx({"g": 0.3, "g_true": 9.0})


def test_missing_cog_says_why():
    with pytest.raises(KeyError, match="cog_model"):
        run(
            {"g": spec(kind="min_distance", of="cog", to="target_bar", axes="yz")},
            track(com=constant([0, 0, 0])),
        )


# --------------------------------------------------------------------------- angle


def tilt(angle: float) -> dict[str, np.ndarray]:
    """pelvis at the origin, neck 0.43 m away, tipped by `angle` rad toward +y."""
    return {
        "pelvis": constant([0, 0, 0]),
        "neck": constant([0, 0.43 * math.sin(angle), 0.43 * math.cos(angle)]),
    }


BODY = {"kind": "angle", "of": ["pelvis", "neck"], "reference": [0, 0, 1], "axes": "yz"}


@pytest.mark.parametrize("lean", [0.3, -0.3, 1.2, -2.0])
def test_body_tilt_sign_in_yz(lean):
    """yz: positive from +y toward +z, so leaning toward +y (forward) is negative."""
    got = run({"tilt": spec(**BODY)}, track(**tilt(lean)))["tilt"]
    assert got == pytest.approx(-lean, abs=1e-12)


def test_angle_ignores_the_component_off_the_plane():
    pts = tilt(0.3)
    pts["neck"] = pts["neck"] + [0.2, 0.0, 0.0]
    assert run({"tilt": spec(**BODY)}, track(**pts))["tilt"] == pytest.approx(-0.3)


def test_angle_is_read_between_the_samples_at_the_grasp():
    neck = np.column_stack([np.zeros_like(T), -np.sin(0.5 * T), np.cos(0.5 * T)])
    tr = track(pelvis=constant([0, 0, 0]), neck=neck)  # angle = 0.5 t
    got = run({"tilt": spec(**BODY)}, tr, grasp=0.51)["tilt"]
    # the markers are interpolated at 0.51 s, between the samples at 30/60 and 31/60 s
    assert got == pytest.approx(0.5 * 0.51, abs=1e-4)
    before = run({"tilt": spec(**BODY)}, tr, grasp=0.51 - 1e-4)["tilt"]
    assert got - before == pytest.approx(0.5e-4, rel=0.05)  # no jump between samples


def test_min_distance_counts_the_track_at_the_window_end():
    """A catch ends the window between two samples: the distance there counts."""
    hand = np.column_stack([np.zeros_like(T), T - 0.6, np.zeros_like(T)])  # at the bar at 1 s
    tr = track(hand_l=hand)
    got = run({"d": spec(kind="min_distance", of="hand_l", to="target_bar", axes="yz")}, tr,
              window=(0.0, 0.995))["d"]
    assert got == pytest.approx(0.005, abs=1e-9)  # the samples alone: 1/60 m at 59/60 s


@pytest.mark.parametrize(
    "axes, reference, axis, expected",
    [
        ("xy", [1, 0, 0], [math.cos(0.2), math.sin(0.2), 0], 0.2),  # +x toward +y: about +z
        ("xy", [1, 0, 0], [math.cos(0.2), -math.sin(0.2), 0], -0.2),
        ("xz", [1, 0, 0], [0, 0, 1], math.pi / 2),  # +x toward +z
        ("yz", [0, 1, 0], [0, 0, 1], math.pi / 2),  # +y toward +z: about +x
        ("yz", [0, 0, 1], [0, 1, 0], -math.pi / 2),
        ("yz", [0, 1, 0], [0, -1, 0], math.pi),  # opposite: +pi, not -pi
        ("xy", [2, 0, 5], [3, 3, -1], math.pi / 4),  # lengths and off-plane parts do not matter
    ],
)
def test_signed_angle_convention(axes, reference, axis, expected):
    assert signed_angle(np.array(reference, float), np.array(axis, float), axes) == pytest.approx(
        expected, abs=1e-12
    )


def test_shoulder_rotation_in_xy():
    """Shoulder line shoulder_l -> shoulder_r turned by 0.25 rad about +z from +x."""
    a = 0.25
    tr = track(
        shoulder_l=constant([-0.19 * math.cos(a), -0.19 * math.sin(a), 0]),
        shoulder_r=constant([0.19 * math.cos(a), 0.19 * math.sin(a), 0]),
    )
    s = spec(kind="angle", of=["shoulder_l", "shoulder_r"], reference=[1, 0, 0], axes="xy")
    assert run({"shld": s}, tr)["shld"] == pytest.approx(0.25)


def test_angle_without_a_plane_component_is_an_error():
    with pytest.raises(ValueError, match="reference"):
        signed_angle(np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), "yz")
    with pytest.raises(ValueError, match="axis"):
        signed_angle(np.array([0, 1.0, 0]), np.array([1.0, 0, 0]), "yz")


# --------------------------------------------------------------------------- deviation


def test_deviation_along_one_axis_at_the_grasp():
    neck = np.column_stack([0.05 + 0.1 * T, 0.4 - 0.2 * T, 0.3 * T])
    tr = track(neck=neck)
    specs = {
        "x_neck": spec(kind="deviation", of="neck", to="target_point", axes="x"),
        "y_bar": spec(kind="deviation", of="neck", to="target_bar", axes="y"),
        "z_bar": spec(kind="deviation", of="neck", to="target_bar", axes="z"),
        "x_bar": spec(kind="deviation", of="neck", to="target_bar", axes="x"),
    }
    got = run(specs, tr, grasp=1.5)
    assert got == pytest.approx({"x_neck": 0.15, "y_bar": -0.3, "z_bar": 0.45, "x_bar": 0.15})


# --------------------------------------------------------------------------- the six together


SIX = {
    "d_hand": spec(
        kind="min_distance", of="hand_l", to="target_bar", axes="yz", target=0.0, tolerance=0.02
    ),
    "x_hand": spec(
        kind="min_distance", of="hand_l", to="target_point", axes="x", target=0.0, tolerance=0.05
    ),
    "g_cog": spec(
        kind="min_distance", of="cog", to="target_bar", axes="yz", target=0.45, tolerance=0.05
    ),
    "theta_body": spec(**BODY, target=0.0, tolerance=0.1),
    "theta_shld": spec(
        kind="angle",
        of=["elbow_l", "elbow_r"],
        reference=[1, 0, 0],
        axes="xy",
        target=0.0,
        tolerance=0.1,
    ),
    "x_neck": spec(
        kind="deviation", of="neck", to="target_point", axes="x", target=0.0, tolerance=0.05
    ),
}


def six_track() -> Track:
    hand = hand_on_a_line(t_star=1.0, d0=0.01)  # x(1 s) = 0.05: on the target point
    return track(
        hand_l=hand,
        cog=constant([0.0, 0.2, -0.4]),
        **tilt(0.2),
        elbow_l=constant([-0.3, 0.0, 0.0]),
        elbow_r=constant([0.3, 0.3, 0.0]),
    )


def test_evaluate_returns_the_six_in_spec_order():
    got = run(SIX, six_track(), window=(0.2, 1.8), grasp=1.0)
    assert list(got) == list(SIX)
    assert got == pytest.approx(
        {
            "d_hand": 0.01,
            "x_hand": 0.0,
            "g_cog": math.hypot(0.2, 0.4),
            "theta_body": -0.2,
            "theta_shld": math.atan2(0.3, 0.6),
            "x_neck": -0.05,
        },
        abs=1e-12,
    )
    assert list(run(dict(reversed(SIX.items())), six_track())) == list(reversed(SIX))


def test_errors_and_tolerance():
    perf = {
        "d_hand": 0.015,
        "x_hand": 0.0,
        "g_cog": 0.35,
        "theta_body": -0.2,
        "theta_shld": float("nan"),
        "x_neck": -0.05,
    }
    e = errors(SIX, perf)
    assert list(e) == list(SIX)
    assert e["d_hand"] == pytest.approx(-0.015)
    assert e["g_cog"] == pytest.approx(0.10)
    assert e["theta_body"] == pytest.approx(0.2)
    ok = within_tolerance(SIX, perf)
    assert ok == {
        "d_hand": True,
        "x_hand": True,
        "g_cog": False,
        "theta_body": False,
        "theta_shld": False,
        "x_neck": True,
    }
    assert within_tolerance(
        {"a": spec(kind="deviation", of="neck", axes="x", target=0.0, tolerance=0.05)}, {"a": -0.05}
    ) == {"a": True}


# --------------------------------------------------------------------------- grasp moment


def test_grasp_moment_is_the_closest_approach_in_the_window():
    tr = track(hand_l=hand_on_a_line(t_star=0.8))
    assert grasp_moment(tr, "hand_l", (0.0, 2.0), BAR) == pytest.approx(0.8)
    assert grasp_moment(tr, "hand_l", (1.0, 2.0), BAR) == pytest.approx(1.0)
    assert grasp_moment(tr, "hand_l", (0.0, 0.5), BAR) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="window"):
        grasp_moment(tr, "hand_l", (3.0, 4.0), BAR)


def test_speed_at_the_grasp_is_the_tracks_central_difference():
    tr = track(hand_l=hand_on_a_line(speed=0.8))
    # the line's speed in yz is 0.8 m/s; x drifts at 0.1 m/s
    yz = run({"v": spec(kind="speed", of="hand_l", axes="yz")}, tr)["v"]
    xyz = run({"v": spec(kind="speed", of="hand_l", axes="xyz")}, tr)["v"]
    assert yz == pytest.approx(0.8, rel=1e-9)
    assert xyz == pytest.approx(math.hypot(0.8, 0.1), rel=1e-9)


# --------------------------------------------------------------------------- normal_angle


def arm(turn: float, bend: float = 0.6) -> dict[str, np.ndarray]:
    """Shoulder, elbow and hand markers of an arm bent `bend` rad at its elbow, whose hinge
    axis is turned `turn` rad about +z from +x (an arm hanging up from the shoulder)."""
    hinge = np.array([math.cos(turn), math.sin(turn), 0.0])
    up = np.array([0.0, 0.0, 1.0])
    across = np.cross(up, hinge)  # in the arm's plane, perpendicular to up
    shoulder = np.array([0.1, 0.2, 1.5])
    elbow = shoulder + 0.24 * up
    hand = elbow + 0.24 * (math.cos(bend) * up + math.sin(bend) * across)
    return {"shoulder_l": constant(shoulder), "elbow_l": constant(elbow),
            "hand_l": constant(hand)}


def hand_turn(**kw) -> IndexSpec:
    kw.setdefault("reference", [1, 0, 0])
    return spec(kind="normal_angle", of=["shoulder_l", "elbow_l", "hand_l"], **kw)


@pytest.mark.parametrize("turn", [0.0, 0.3, -0.5, 1.2, math.pi - 0.4])
def test_normal_angle_is_the_turn_of_the_elbows_hinge_from_the_reference_line(turn):
    value = run({"h": hand_turn()}, track(**arm(turn)))["h"]
    assert value == pytest.approx(min(abs(turn), math.pi - abs(turn)), abs=1e-9)


def test_normal_angle_is_the_same_for_the_mirror_image():
    from brachi.engine.mirror import mirror_flips, mirror_spec

    mirror = np.diag([-1.0, 1.0, 1.0])
    left = arm(0.4, bend=0.3)
    right = {name.replace("_l", "_r"): p @ mirror for name, p in left.items()}
    index = hand_turn(reference=[1, 0.5, 0.2])
    mirrored = mirror_spec(index)
    assert mirrored.of == ["shoulder_r", "elbow_r", "hand_r"] and not mirror_flips(index)
    assert run({"h": mirrored}, track(**right))["h"] == pytest.approx(
        run({"h": index}, track(**left))["h"], abs=1e-12)


def test_normal_angle_of_markers_on_a_line_is_nan():
    assert math.isnan(run({"h": hand_turn()}, track(**arm(0.3, bend=0.0)))["h"])


@pytest.mark.parametrize("kw, message", [
    ({"of": ["shoulder_l", "elbow_l"]}, "three markers"),
    ({"of": ["shoulder_l", "elbow_l", "elbow_l"]}, "three different markers"),
    ({"reference": [0, 0, 0]}, "non-zero 3-vector"),
    ({"axes": "xy"}, "in space"),
])
def test_normal_angle_shape_errors(kw, message):
    args = {"kind": "normal_angle", "of": ["shoulder_l", "elbow_l", "hand_l"],
            "reference": [1, 0, 0], "target": 0.0, "tolerance": 0.1, **kw}
    with pytest.raises(ValueError, match=message):
        IndexSpec(**args)
