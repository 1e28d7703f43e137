"""The paper's rule on plain math: no simulator."""

import numpy as np
import pytest

from brachi.learn.newton import SingularStep, clamp_step, newton_step, probe_points


def test_probe_points_perturb_one_coefficient_each() -> None:
    r = np.array([1.0, 2.0, 3.0])
    R = probe_points(r, 0.05)
    assert R.shape == (3, 3)
    np.testing.assert_array_equal(R[:, 0], r)
    np.testing.assert_allclose(R[:, 1], [1.05, 2.0, 3.0])
    np.testing.assert_allclose(R[:, 2], [1.0, 2.05, 3.0])


def test_one_step_lands_on_the_root_of_a_linear_map() -> None:
    rng = np.random.default_rng(7)
    W_true = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    r_star = rng.uniform(0.5, 1.5, size=6)
    p_star = W_true @ r_star
    r = np.ones(6)
    R = probe_points(r, 0.05)
    P = W_true @ R
    step = newton_step(R, P, p_star)
    np.testing.assert_allclose(step.W, W_true, atol=1e-9)
    np.testing.assert_allclose(r + step.dr, r_star, atol=1e-9)


def test_mildly_nonlinear_map_converges() -> None:
    # W = P R^-1 is a secant through the origin, not the Jacobian: convergence is linear, each
    # step cutting the error by about the map's curvature over its slope (here ~8x).
    def perf(r: np.ndarray) -> np.ndarray:
        return np.array([2 * r[0] + 0.1 * r[1] ** 2, r[1] + 0.2 * np.sin(r[0])])

    r_star = np.array([1.2, 0.8])
    target = perf(r_star)
    r = np.ones(2)
    errors = []
    for _ in range(6):
        R = probe_points(r, 0.05)
        P = np.column_stack([perf(R[:, j]) for j in range(R.shape[1])])
        r = r + newton_step(R, P, target).dr
        errors.append(np.linalg.norm(r - r_star))
    assert errors[0] < 0.02
    assert errors[-1] < 1e-6
    assert all(b < a / 5 for a, b in zip(errors, errors[1:], strict=False))


def test_singular_w_is_reported() -> None:
    R = probe_points(np.ones(2), 0.05)
    P = np.array([[1.0, 1.0], [2.0, 2.0]]) @ R  # rank one
    with pytest.raises(SingularStep, match="W is ill-conditioned"):
        newton_step(R, P, np.array([1.0, 1.0]))


def test_clamp_keeps_direction() -> None:
    np.testing.assert_allclose(clamp_step(np.array([1.0, -0.25]), 0.5), [0.5, -0.125])
    np.testing.assert_allclose(clamp_step(np.array([0.1, -0.2]), 0.5), [0.1, -0.2])
