"""Scan-to-map registration: a known 6-DOF offset of a synthetic room is recovered; in a corridor
without ends, the forward direction is projected out and keeps the prediction."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.lego.scan_to_map import LocalMap, ScanToMapError, register
from slamgym.evaluation.frontends.loam import optimization as opt


def _room(rng, n=6000, corridor=False):
    """Surface points of a 20 m x 12 m x 5 m room (or a corridor 4 m wide, open at both ends
    along x, its floor 0.8 m below the origin as under the LiDAR) and corner points on
    vertical lines (pillar edges; none in the corridor)."""
    if corridor:
        x = rng.uniform(-30, 30, n)
        side = rng.integers(0, 4, n)
        # the faces without their shared edges, so every 5-point fit is one face's plane
        y = np.where(side == 0, -2.0, np.where(side == 1, 2.0, rng.uniform(-1.2, 1.2, n)))
        z = np.where(side == 2, -0.8, np.where(side == 3, 3.2, rng.uniform(0.0, 2.4, n)))
        return np.c_[x, y, z], np.zeros((0, 3))
    face = rng.integers(0, 6, n)
    p = np.c_[rng.uniform(-10, 10, n), rng.uniform(-6, 6, n), rng.uniform(0, 5, n)]
    p[face == 0, 0], p[face == 1, 0] = -10.0, 10.0
    p[face == 2, 1], p[face == 3, 1] = -6.0, 6.0
    p[face == 4, 2], p[face == 5, 2] = 0.0, 5.0
    lines = np.array([[2.0, 1.0], [-3.0, 2.5], [4.0, -3.0], [-6.0, -2.0], [7.0, 4.0], [0.0, -5.0]])
    z = np.arange(0.0, 5.0, 0.05)
    corners = np.concatenate([np.c_[np.full_like(z, a), np.full_like(z, b), z] for a, b in lines])
    return p, corners


def _scan(rng, surfaces, corners, T, n_s=1500, n_c=120):
    """A subset of the scene seen from pose T (map <- scan): points in the scan frame."""
    s = surfaces[rng.choice(len(surfaces), n_s, replace=False)]
    c = corners[rng.choice(len(corners), min(n_c, len(corners)), replace=False)]
    inv = np.linalg.inv(T)
    return c @ inv[:3, :3].T + inv[:3, 3], s @ inv[:3, :3].T + inv[:3, 3]


def test_recovers_a_known_offset():
    rng = np.random.default_rng(0)
    surfaces, corners = _room(rng, 20000)
    local = LocalMap(corners, surfaces)
    true = opt.to_matrix(np.array([0.25, -0.15, 0.05, 0.02, -0.015, 0.06]))
    sc, ss = _scan(rng, surfaces, corners, true)
    out = register(np.eye(4), sc, ss, local, iterations=10)
    assert out.updated and not out.degenerate
    err = np.linalg.inv(true) @ out.pose
    assert np.linalg.norm(err[:3, 3]) < 0.01
    assert np.degrees(np.arccos(np.clip((np.trace(err[:3, :3]) - 1) / 2, -1, 1))) < 0.1


def test_corridor_forward_direction_keeps_the_prediction():
    rng = np.random.default_rng(1)
    surfaces, corners = _room(rng, 20000, corridor=True)
    local = LocalMap(np.c_[np.zeros(20), np.zeros(20), np.arange(20.0)], surfaces)
    true = opt.to_matrix(np.array([0.0, 0.1, 0.03, 0.0, 0.0, 0.02]))
    _, ss = _scan(rng, surfaces, corners, true, n_s=3000)
    guess = opt.to_matrix(np.array([0.4, 0.0, 0.0, 0.0, 0.0, 0.0]))  # 0.4 m ahead in x
    out = register(guess, np.zeros((0, 3)), ss, local, iterations=10)
    assert out.degenerate
    x = opt.from_matrix(out.pose)
    assert x[opt.TX] == pytest.approx(0.4, abs=1e-6)  # the free direction: not updated
    assert x[opt.TY] == pytest.approx(0.1, abs=1e-3)
    assert x[opt.YAW] == pytest.approx(0.02, abs=1e-3)


def test_too_small_a_map_leaves_the_pose():
    local = LocalMap(np.zeros((3, 3)), np.zeros((50, 3)))
    T = opt.to_matrix(np.array([1.0, 2.0, 0.0, 0.0, 0.0, 0.3]))
    out = register(T, np.ones((10, 3)), np.ones((200, 3)), local)
    assert not out.updated
    np.testing.assert_array_equal(out.pose, T)


def test_non_finite_inputs_are_named():
    rng = np.random.default_rng(0)
    surfaces, corners = _room(rng, 2000)
    local = LocalMap(corners, surfaces)
    bad = np.eye(4)
    bad[0, 3] = np.nan
    with pytest.raises(ScanToMapError, match="predicted pose is not finite"):
        register(bad, corners[:10], surfaces[:100], local)
    s = surfaces[:100].copy()
    s[[3, 7], 1] = np.inf
    with pytest.raises(ScanToMapError, match="2 of the scan's 100 surface points"):
        register(np.eye(4), corners[:10], s, local)
