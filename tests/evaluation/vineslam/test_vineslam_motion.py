"""Propagation: the prior's motion composed per particle, noise growing with the motion."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.vineslam_pf.motion import (
    MotionError,
    MotionNoise,
    deskew,
    propagate,
)
from slamgym.evaluation.frontends.vineslam_pf.particles import ParticleSet


def _delta(dx, yaw):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T[0, 3] = dx
    return T


def test_noise_free_motion_is_composed_in_the_body_frame():
    start = np.eye(4)
    start[:3, :3] = Rotation.from_euler("z", math.pi / 2).as_matrix()  # facing +y
    p = ParticleSet.around(start, 3)
    propagate(p, _delta(1.0, 0.1), MotionNoise(0, 0, 0, 0, 0, 0), np.random.default_rng(0))
    np.testing.assert_allclose(p.t, [[0.0, 1.0, 0.0]] * 3, atol=1e-12)
    yaw = Rotation.from_matrix(p.R).as_euler("ZYX")[:, 0]
    np.testing.assert_allclose(yaw, math.pi / 2 + 0.1)


def test_noise_scales_with_motion():
    noise = MotionNoise(floor_trans=0.001, floor_rot=0.0001, k_tt=0.05, k_rt=0.01)
    spreads = []
    for dx in (0.0, 1.0):
        p = ParticleSet.around(np.eye(4), 4000)
        propagate(p, _delta(dx, 0.0), noise, np.random.default_rng(1))
        spreads.append(p.t[:, 1].std())
    assert spreads[0] == pytest.approx(0.001, rel=0.1)
    assert spreads[1] == pytest.approx(0.051, rel=0.1)


def test_extra_trans_widens_the_driving_plane_only():
    noise = MotionNoise(floor_trans=0.001, k_tt=0.05, off_plane_scale=0.5)
    p = ParticleSet.around(np.eye(4), 4000)
    propagate(p, _delta(0.1, 0.0), noise, np.random.default_rng(3), extra_trans=0.05)
    s = 0.001 + 0.05 * 0.1
    assert p.t[:, 0].std() == pytest.approx(s + 0.05, rel=0.1)
    assert p.t[:, 1].std() == pytest.approx(s + 0.05, rel=0.1)
    assert p.t[:, 2].std() == pytest.approx(0.5 * s, rel=0.1)  # z: its share of the motion's
    assert p.xyzrpy()[:, 5].std() < 0.01  # the rotation's noise is not widened


def test_off_plane_scale_zero_keeps_planar():
    p = ParticleSet.around(np.eye(4), 500)
    propagate(p, _delta(0.5, 0.2), MotionNoise(off_plane_scale=0.0), np.random.default_rng(2))
    assert np.abs(p.t[:, 2]).max() == 0.0
    rpy = p.xyzrpy()
    assert np.abs(rpy[:, 3:5]).max() < 1e-12
    assert rpy[:, 1].std() > 0.005  # in-plane noise is there


def test_index_moves_only_those_particles():
    p = ParticleSet.around(np.eye(4), 4)
    some = np.array([True, False, True, False])
    propagate(p, _delta(1.0, 0.0), MotionNoise(0, 0, 0, 0, 0, 0), np.random.default_rng(0), some)
    propagate(p, _delta(0.0, 0.3), MotionNoise(0, 0, 0, 0, 0, 0), np.random.default_rng(0), ~some)
    np.testing.assert_allclose(p.t[:, 0], [1.0, 0.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(p.xyzrpy()[:, 5], [0.0, 0.3, 0.0, 0.3], atol=1e-12)


def test_deskew_moves_points_to_the_scan_end():
    # sensor moving 0.1 m along x over the scan: a point seen at f = 0 at x = 5 is 4.9 m ahead
    # of the end pose
    d = _delta(0.1, 0.0)
    out = deskew(np.array([[5.0, 0.0, 0.0], [5.0, 0.0, 0.0]]), np.array([0.0, 1.0]), d)
    np.testing.assert_allclose(out, [[4.9, 0.0, 0.0], [5.0, 0.0, 0.0]], atol=1e-12)


def test_bad_values():
    with pytest.raises(MotionError, match="k_tt"):
        MotionNoise(k_tt=-1.0)
    with pytest.raises(MotionError, match="4x4"):
        propagate(ParticleSet.around(np.eye(4), 2), np.eye(3), MotionNoise(), None)
    with pytest.raises(MotionError, match="extra_trans"):
        propagate(ParticleSet.around(np.eye(4), 2), np.eye(4), MotionNoise(), None, None, -0.1)
