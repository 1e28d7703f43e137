"""The 60 Hz tracker sampler, the centre-of-gravity model, and that model on the real robot."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import brachi.assets
from brachi.measure.tracking import (
    CogModel,
    LiveTracker,
    Mirror,
    Record,
    Segment,
    Track,
    sample,
    sample_times,
)
from brachi.sim.cog_model import cog_model, robot_com

PHYS_DT = 0.002  # s: 500 Hz physics


def make_record(duration: float = 2.0, t0: float = 0.0, names=("a", "b")) -> Record:
    """A 500 Hz record whose site 'a' is (t, 2t, t^2) and 'b' = a + (1, 0, 0); com = (0, t, 0)."""
    n = int(round(duration / PHYS_DT)) + 1
    t = t0 + np.arange(n) * PHYS_DT
    a = np.stack([t, 2 * t, t**2], axis=1)
    sites = {names[0]: a, names[1]: a + [1.0, 0.0, 0.0]}
    com = np.stack([np.zeros_like(t), t, np.zeros_like(t)], axis=1)
    return Record(time=t, sites=sites, com=com)


# --------------------------------------------------------------------------- Record / Track


def test_record_copies_and_freezes_arrays():
    t = np.array([0.0, 0.1])
    pos = np.zeros((2, 3))
    rec = Record(time=t, sites={"a": pos}, com=pos)
    t[0] = 5.0
    assert rec.time[0] == 0.0
    with pytest.raises(ValueError):
        rec.sites["a"][0, 0] = 1.0


@pytest.mark.parametrize(
    "time, site, com, message",
    [
        ([0.0, 0.0], np.zeros((2, 3)), np.zeros((2, 3)), "strictly increasing"),
        ([0.0, 0.1], np.zeros((3, 3)), np.zeros((2, 3)), "sites\\['a'\\]"),
        ([0.0, 0.1], np.zeros((2, 3)), np.zeros((2, 2)), "com"),
        ([], np.zeros((0, 3)), np.zeros((0, 3)), "at least one"),
    ],
)
def test_record_rejects_bad_shapes(time, site, com, message):
    with pytest.raises(ValueError, match=message):
        Record(time=np.array(time), sites={"a": site}, com=com)


def test_record_reserves_cog_and_com():
    with pytest.raises(ValueError, match="reserved"):
        Record(time=np.array([0.0]), sites={"cog": np.zeros((1, 3))}, com=np.zeros((1, 3)))


def test_track_nearest_prefers_earlier_on_tie():
    track = Track(time=np.array([0.0, 1.0, 2.0]), points={})
    assert track.nearest(0.5) == 0
    assert track.nearest(0.51) == 1
    assert track.nearest(9.0) == 2
    with pytest.raises(ValueError):
        track.nearest(float("nan"))


# --------------------------------------------------------------------------- sampling


def test_two_seconds_at_500hz_give_121_samples_at_k_over_60():
    track = sample(make_record(2.0), ["a"])
    assert track.time.shape == (121,)
    np.testing.assert_array_equal(track.time, np.arange(121) / 60.0)
    assert set(track.points) == {"a", "com"}


def test_last_sample_survives_rounding_of_the_record_end():
    rec = make_record(2.0)
    t = rec.time.copy()
    t[-1] = 2.0 - 1e-13
    short = Record(time=t, sites=rec.sites, com=rec.com)
    assert sample(short, ["a"]).time[-1] == 2.0
    assert sample_times(0.0, 2.0 - 1e-6, 60.0).size == 120


def test_samples_start_at_the_first_k_inside_a_late_record():
    track = sample(make_record(1.0, t0=0.01), ["a"])
    # 0.01 .. 1.01 s holds k = 1 .. 60
    np.testing.assert_array_equal(track.time, np.arange(1, 61) / 60.0)


def test_samples_are_linear_interpolation_between_physics_steps():
    track = sample(make_record(2.0), ["a", "b"], rate=60.0)
    t = track.time
    # x and y are linear in t: interpolation is exact.
    np.testing.assert_allclose(track.points["a"][:, 0], t, atol=1e-12)
    np.testing.assert_allclose(track.points["a"][:, 1], 2 * t, atol=1e-12)
    # z = t^2 is interpolated on the chord between neighbouring physics samples.
    i = np.minimum(np.floor(t / PHYS_DT + 1e-9).astype(int), 999)
    t_i, t_j = i * PHYS_DT, (i + 1) * PHYS_DT
    chord = t_i**2 + (t - t_i) * (t_i + t_j)
    np.testing.assert_allclose(track.points["a"][:, 2], chord, atol=1e-12)
    # 1/60 s lies between physics samples 8 (0.016 s) and 9 (0.018 s)
    assert track.points["a"][1, 2] == pytest.approx(0.016**2 + (1 / 60 - 0.016) * 0.034)
    np.testing.assert_allclose(track.points["b"] - track.points["a"], [[1.0, 0, 0]] * 121)
    np.testing.assert_allclose(track.points["com"][:, 1], t, atol=1e-12)


def test_the_live_tracker_takes_the_samples_the_offline_one_takes():
    """Fed the record step by step, it holds sample() 's last sample at each step."""
    record = make_record(0.5)
    offline = sample(record, ["a", "b"])
    live = LiveTracker(2, 60.0, 0.0)
    positions = np.stack([record.sites["a"], record.sites["b"]], axis=1)
    live.reset(0.0, positions[0], np.random.default_rng(0))
    held = [live.latest.copy()]
    for t, p in zip(record.time[1:], positions[1:], strict=True):
        live.update(float(t), p)
        held.append(live.latest.copy())
    last = np.searchsorted(offline.time, record.time + 1e-9, side="right") - 1
    want = np.stack([offline.points["a"][last], offline.points["b"][last]], axis=1)
    np.testing.assert_allclose(np.array(held), want, atol=1e-12)


def test_other_rates():
    assert sample(make_record(2.0), ["a"], rate=100.0).time.size == 201
    np.testing.assert_allclose(sample(make_record(1.0), ["a"], rate=7.0).time, np.arange(8) / 7)


def test_noise_is_reproducible_with_a_seed_and_follows_marker_order():
    rec = make_record(2.0)
    clean = sample(rec, ["a", "b"])
    one = sample(rec, ["a", "b"], noise=0.01, rng=np.random.default_rng(7))
    two = sample(rec, ["a", "b"], noise=0.01, rng=np.random.default_rng(7))
    other = sample(rec, ["a", "b"], noise=0.01, rng=np.random.default_rng(8))
    for name in ("a", "b"):
        np.testing.assert_array_equal(one.points[name], two.points[name])
        assert not np.array_equal(one.points[name], other.points[name])
    ref = np.random.default_rng(7)
    for name in ("a", "b"):  # drawn marker by marker, in the order followed
        np.testing.assert_allclose(
            one.points[name] - clean.points[name],
            ref.normal(0.0, 0.01, (121, 3)),
            rtol=0,
            atol=1e-15,
        )
    # the true COM carries no noise
    np.testing.assert_array_equal(one.points["com"], clean.points["com"])


def test_noise_has_the_requested_std():
    rec = make_record(200.0)  # 12001 samples x 3 coordinates x 2 markers
    clean = sample(rec, ["a", "b"])
    noisy = sample(rec, ["a", "b"], noise=0.004, rng=np.random.default_rng(0))
    err = np.concatenate([noisy.points[n] - clean.points[n] for n in ("a", "b")])
    assert err.std() == pytest.approx(0.004, rel=0.02)
    assert abs(err.mean()) < 0.004 * 0.02
    np.testing.assert_allclose(err.std(axis=0), 0.004, rtol=0.04)


def test_noise_needs_a_generator_and_a_sane_value():
    rec = make_record(0.1)
    with pytest.raises(ValueError, match="Generator"):
        sample(rec, ["a"], noise=0.001)
    with pytest.raises(ValueError, match="noise"):
        sample(rec, ["a"], noise=-0.001, rng=np.random.default_rng(0))
    sample(rec, ["a"], noise=0.0)  # no rng needed without noise


def test_unknown_marker_is_an_error():
    with pytest.raises(KeyError, match="'nose'"):
        sample(make_record(0.1), ["a", "nose"])
    with pytest.raises(ValueError, match="computed"):
        sample(make_record(0.1), ["com"])


# --------------------------------------------------------------------------- CogModel


def test_cog_is_the_mass_weighted_mean_of_segment_centres():
    model = CogModel(segments=(Segment("a", "b", 1.0, 0.5), Segment("b", "c", 3.0, 0.0)))
    pts = {"a": np.array([0.0, 0, 0]), "b": np.array([2.0, 0, 0]), "c": np.array([9.0, 9, 9])}
    # centres (1, 0, 0) x 1 kg and (2, 0, 0) x 3 kg
    np.testing.assert_allclose(model.estimate(pts), [1.75, 0, 0])
    assert model.markers == ("a", "b", "c")
    assert model.total_mass == 4.0


def test_cog_derived_shoulders_and_mirror():
    legs = Mirror(segments=(Segment("hip", "knee", 2.0, 0.5),), offset=0.2)
    model = CogModel(segments=(Segment("shoulders", "hip", 4.0, 0.0),), mirror=legs)
    assert set(model.markers) == {"shoulder_l", "shoulder_r", "hip", "knee"}
    assert model.total_mass == 8.0
    # shoulders lie along y here, so the right leg is the left moved 0.2 m along +y
    pts = {
        "shoulder_l": np.array([[0.0, -1.0, 1.0]]),
        "shoulder_r": np.array([[0.0, 1.0, 1.0]]),
        "hip": np.array([[0.0, -0.1, 0.0]]),
        "knee": np.array([[0.0, -0.1, -0.4]]),
    }
    # trunk (0, 0, 1) x 4; left leg (0, -0.1, -0.2) x 2; right leg (0, 0.1, -0.2) x 2
    np.testing.assert_allclose(model.estimate(pts), [[0.0, 0.0, 0.4]])


def test_cog_missing_marker_is_an_error():
    model = CogModel(segments=(Segment("a", "b", 1.0, 0.5),))
    with pytest.raises(KeyError, match="'b'"):
        model.estimate({"a": np.zeros(3)})


def test_sample_estimates_cog_from_the_noisy_markers_and_follows_its_markers():
    model = CogModel(segments=(Segment("a", "b", 1.0, 0.25),))
    rec = make_record(1.0)
    track = sample(rec, ["a"], noise=0.01, rng=np.random.default_rng(3), cog_model=model)
    assert list(track.points) == ["a", "b", "cog", "com"]
    np.testing.assert_allclose(
        track.points["cog"], track.points["a"] + 0.25 * (track.points["b"] - track.points["a"])
    )
    clean = sample(rec, ["a"], cog_model=model)
    np.testing.assert_allclose(clean.points["cog"], clean.points["a"] + [0.25, 0, 0])


# --------------------------------------------------------------------------- the real robot


@pytest.fixture(scope="module")
def robot() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(brachi.assets.ROBOT_XML))


def _pose(
    model: mujoco.MjModel, free: str, sup: str, rng: np.random.Generator, leg_side: float
) -> np.ndarray:
    """qpos0 moved and turned at random, supporting elbow straight, free arm and legs random;
    both legs share their angles (the hinge axes are mirrored, so this is the 'legs move
    together' of the paper); roll, yaw and ankle roll of the hips within +-leg_side rad."""
    q = model.qpos0.copy()
    q[:3] += rng.normal(0.0, 0.5, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)

    def uniform(joint: str, bound: float = np.inf) -> float:
        lo, hi = model.joint(joint).range
        return rng.uniform(max(lo, -bound), min(hi, bound))

    def put(joint: str, value: float) -> None:
        q[model.joint(joint).qposadr[0]] = value

    for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow"):
        put(f"{j}_{free}", uniform(f"{j}_{free}"))
    for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw"):
        put(f"{j}_{sup}", uniform(f"{j}_{sup}"))
    put(f"elbow_{sup}", 0.0)
    for j, bound in (
        ("hip_pitch", np.inf),
        ("knee", np.inf),
        ("ankle_pitch", np.inf),
        ("hip_roll", leg_side),
        ("hip_yaw", leg_side),
        ("ankle_roll", leg_side),
    ):
        value = uniform(f"{j}_l", bound)
        put(f"{j}_l", value)
        put(f"{j}_r", value)
    return q


def _markers_and_com(model, qpos, names):
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    return {n: data.site(n).xpos.copy() for n in names}, robot_com(model, data)


def test_cog_model_numbers_at_qpos0(robot):
    model = cog_model(robot, "left")
    assert model.total_mass == pytest.approx(float(robot.body_subtreemass[robot.body("torso").id]))
    seg = {(s.a, s.b): s for s in model.segments}
    assert set(seg) == {
        ("hand_r", "shoulder_r"),
        ("shoulder_l", "elbow_l"),
        ("elbow_l", "hand_l"),
        ("pelvis", "neck"),
    }
    assert seg["hand_r", "shoulder_r"].mass == pytest.approx(2.6)
    assert seg["shoulder_l", "elbow_l"].frac == pytest.approx(0.5)  # capsule centre
    assert seg["pelvis", "neck"].mass == pytest.approx(8.2)  # trunk + head
    assert model.mirror is not None
    assert model.mirror.offset == pytest.approx(0.17)  # hip spacing
    assert [(s.a, s.b) for s in model.mirror.segments] == [
        ("pelvis", "knee_l"),
        ("knee_l", "ankle_l"),
    ]
    assert all(0.0 <= s.frac <= 1.0 for s in (*model.segments, *model.mirror.segments))
    right = cog_model(robot, "right")
    assert {(s.a, s.b) for s in right.segments} >= {
        ("hand_l", "shoulder_l"),
        ("shoulder_r", "elbow_r"),
    }
    with pytest.raises(ValueError, match="free_hand"):
        cog_model(robot, "middle")


@pytest.mark.parametrize("free_hand", ["left", "right"])
def test_cog_estimate_at_qpos0_is_within_a_centimetre(robot, free_hand):
    model = cog_model(robot, free_hand)
    pts, com = _markers_and_com(robot, robot.qpos0, model.markers)
    assert np.linalg.norm(model.estimate(pts) - com) < 0.01


@pytest.mark.parametrize("free_hand", ["left", "right"])
@pytest.mark.parametrize("leg_side, tol", [(0.0, 0.015), (0.2, 0.03)])
def test_cog_estimate_in_random_poses(robot, free_hand, leg_side, tol):
    f, s = ("l", "r") if free_hand == "left" else ("r", "l")
    model = cog_model(robot, free_hand)
    rng = np.random.default_rng(11)
    for _ in range(40):
        pts, com = _markers_and_com(robot, _pose(robot, f, s, rng, leg_side), model.markers)
        assert np.linalg.norm(model.estimate(pts) - com) < tol


def test_sampled_cog_follows_the_true_com_through_the_tracker(robot):
    """A record of poses from the simulator, sampled with 2 mm noise: cog stays near com."""
    model = cog_model(robot, "left")
    rng = np.random.default_rng(5)
    names = brachi.assets.marker_names()
    q0, q1 = (_pose(robot, "l", "r", rng, 0.0) for _ in range(2))
    time = np.arange(51) * 0.01
    sites = {n: np.zeros((time.size, 3)) for n in names}
    com = np.zeros((time.size, 3))
    for i, w in enumerate(np.linspace(0.0, 1.0, time.size)):
        q = (1 - w) * q0 + w * q1
        q[3:7] /= np.linalg.norm(q[3:7])
        pts, com[i] = _markers_and_com(robot, q, names)
        for n in names:
            sites[n][i] = pts[n]
    record = Record(time=time, sites=sites, com=com)
    track = sample(
        record, ["hand_l", "neck"], noise=0.002, rng=np.random.default_rng(0), cog_model=model
    )
    assert track.time.size == 31
    assert set(model.markers) <= set(track.points)
    err = np.linalg.norm(track.points["cog"] - track.points["com"], axis=1)
    assert err.max() < 0.02
