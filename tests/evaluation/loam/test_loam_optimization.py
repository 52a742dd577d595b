"""Two-step LM on exact correspondences: planes fix roll, pitch, z and nothing else; edges fix
x, y, yaw; degenerate directions are left alone."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam import optimization as opt

TRUE = np.array([0.07, -0.02, 0.015, np.radians(0.8), np.radians(-0.6), np.radians(2.5)])


def _planes(rng, n=200):
    """Points p and floor/ceiling planes (n, d) with T p on the plane, T = TRUE."""
    T = opt.to_matrix(TRUE)
    q = np.c_[rng.uniform(-10, 10, (n, 2)), np.where(rng.random(n) < 0.7, -0.8, 4.2)]
    normal = np.tile([0.0, 0.0, 1.0], (n, 1))
    d = -q[:, 2]
    return (q - T[:3, 3]) @ T[:3, :3], normal, d


def _lines(rng, n=200):
    """Points p and vertical lines (a, u) through T p at scattered corners."""
    T = opt.to_matrix(TRUE)
    corners = rng.uniform(-10, 10, (n, 2))
    q = np.c_[corners, rng.uniform(-0.5, 3.0, n)]
    a = np.c_[corners, rng.uniform(-0.5, 3.0, n)]  # elsewhere on the same line
    u = np.tile([0.0, 0.0, 1.0], (n, 1))
    return (q - T[:3, 3]) @ T[:3, :3], a, u


def test_matrix_round_trip():
    np.testing.assert_allclose(opt.from_matrix(opt.to_matrix(TRUE)), TRUE, atol=1e-12)


def test_planes_fix_roll_pitch_z_only():
    p, n, d = _planes(np.random.default_rng(0))
    start = TRUE.copy()
    start[[opt.ROLL, opt.PITCH, opt.TZ]] = 0.0
    x = opt.solve_planes(start, p, n, d, iterations=10)
    np.testing.assert_allclose(x, TRUE, atol=1e-9)
    # starting off in x, y, yaw: those stay where they were
    off = np.zeros(6)
    x = opt.solve_planes(off, p, n, d, iterations=10)
    assert np.all(x[[opt.TX, opt.TY, opt.YAW]] == 0.0)
    assert abs(x[opt.TZ] - TRUE[opt.TZ]) < 1e-3


def test_edges_fix_x_y_yaw_only():
    p, a, u = _lines(np.random.default_rng(1))
    start = TRUE.copy()
    start[[opt.TX, opt.TY, opt.YAW]] = 0.0
    x = opt.solve_edges(start, p, a, u, iterations=10)
    np.testing.assert_allclose(x, TRUE, atol=1e-9)
    assert np.all(x[[opt.ROLL, opt.PITCH, opt.TZ]] == start[[opt.ROLL, opt.PITCH, opt.TZ]])


def test_corridor_walls_fix_y_and_yaw_and_leave_x_alone():
    """Two parallel walls (a corridor along x, no edges): their planes give y and yaw; x, the
    corridor's free direction, is degenerate, so it keeps its start value exactly."""
    rng = np.random.default_rng(3)
    T = opt.to_matrix(TRUE)
    side = np.where(rng.random(300) < 0.5, 1.7, -1.7)
    q = np.c_[rng.uniform(-10, 10, 300), side, rng.uniform(-0.5, 2.0, 300)]
    normal = np.c_[np.zeros(300), np.sign(side), np.zeros(300)]
    p = (q - T[:3, 3]) @ T[:3, :3]
    start = TRUE.copy()
    start[[opt.TX, opt.TY, opt.YAW]] = [0.02, 0.03, 0.0]
    none = np.zeros((0, 3))
    x = opt.solve_edges(
        start, none, none, none, iterations=10, walls=(p, normal, -1.7 * np.ones(300))
    )
    assert x[opt.TX] == start[opt.TX]  # not updated: the projection keeps the guess
    assert abs(x[opt.TY] - TRUE[opt.TY]) < 1e-6 and abs(x[opt.YAW] - TRUE[opt.YAW]) < 1e-6
    assert np.all(x[[opt.ROLL, opt.PITCH, opt.TZ]] == start[[opt.ROLL, opt.PITCH, opt.TZ]])


def test_outliers_are_down_weighted():
    rng = np.random.default_rng(2)
    p, a, u = _lines(rng)
    a[:20, :2] += rng.uniform(0.3, 1.0, (20, 2))  # 10 % wrong matches, 0.3-1 m off
    start = TRUE.copy()
    start[[opt.TX, opt.TY, opt.YAW]] = 0.0
    x = opt.solve_edges(start, p, a, u, iterations=10)
    huber = np.abs(x - TRUE)[[opt.TX, opt.TY]].max()
    plain = opt.solve_edges(start, p, a, u, iterations=10, huber_m=1e3)
    assert huber < 0.5 * np.abs(plain - TRUE)[[opt.TX, opt.TY]].max()


def test_a_degenerate_direction_is_not_updated():
    # every line parallel to x: sliding along x is unobservable (a corridor without ends)
    p, a, u = _lines(np.random.default_rng(3))
    u = np.tile([1.0, 0.0, 0.0], (len(p), 1))
    a = a.copy()
    T = opt.to_matrix(TRUE)
    a[:, 1:] = (p @ T[:3, :3].T + T[:3, 3])[:, 1:]  # the lines through the points, along x
    start = np.zeros(6)
    start[[opt.ROLL, opt.PITCH, opt.TZ]] = TRUE[[opt.ROLL, opt.PITCH, opt.TZ]]
    x = opt.solve_edges(start, p, a, u, iterations=10)
    assert x[opt.TX] == pytest.approx(0.0, abs=1e-9)  # kept, not driven anywhere


def test_too_few_or_mismatched_correspondences():
    x0 = np.zeros(6)
    np.testing.assert_array_equal(
        opt.solve_planes(x0, np.zeros((2, 3)), np.zeros((2, 3)), np.zeros(2)), x0
    )
    with pytest.raises(opt.OptimizationError, match="one correspondence each"):
        opt.solve_edges(x0, np.zeros((5, 3)), np.zeros((4, 3)), np.zeros((5, 3)))
