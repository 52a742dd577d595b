"""Degeneracy projection: the weak eigen-directions are dropped, the step has no part in them."""

import numpy as np

from slamgym.evaluation.frontends.loam import degeneracy


def test_weak_direction_is_projected_out():
    rng = np.random.default_rng(0)
    Q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    H = Q @ np.diag([5.0, 400.0, 900.0]) @ Q.T  # Q[:, 0] barely constrained
    proj = degeneracy.projection(H, 100.0)
    assert proj.degenerate and proj.basis.shape == (3, 2)
    step = proj.step(H, rng.normal(size=3))
    assert abs(step @ Q[:, 0]) < 1e-12
    P = proj.matrix()
    np.testing.assert_allclose(P @ Q[:, 1:], Q[:, 1:], atol=1e-12)
    np.testing.assert_allclose(P @ Q[:, 0], 0.0, atol=1e-12)


def test_well_constrained_gives_the_gauss_newton_step():
    H = np.diag([20.0, 30.0, 40.0])
    g = np.array([1.0, -2.0, 3.0])
    proj = degeneracy.projection(H, degeneracy.ODOMETRY_THRESHOLD)
    assert not proj.degenerate
    np.testing.assert_allclose(proj.step(H, g), -np.linalg.solve(H, g))


def test_all_weak_gives_no_step():
    proj = degeneracy.projection(np.eye(2), 10.0)
    assert proj.basis.shape == (2, 0)
    np.testing.assert_array_equal(proj.step(np.eye(2), np.ones(2)), 0.0)
