"""Particle set: construction, xyzrpy round trip, weighted mean and best."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.vineslam_pf.particles import ParticleError, ParticleSet


def test_xyzrpy_round_trip_and_mean():
    x = np.array([[1.0, 2.0, 0.1, 0.01, -0.02, 0.5], [1.2, 2.2, 0.1, 0.01, -0.02, 0.7]])
    p = ParticleSet.from_xyzrpy(x)
    np.testing.assert_allclose(p.xyzrpy(), x, atol=1e-12)
    p.log_w = np.log([1.0, 3.0])
    m = p.mean()
    np.testing.assert_allclose(m[:3, 3], [1.15, 2.15, 0.1], atol=1e-12)
    yaw = np.arctan2(m[1, 0], m[0, 0])
    assert 0.6 < yaw < 0.7  # weighted towards the heavier particle
    np.testing.assert_allclose(p.best()[:3, 3], x[1, :3])


def test_bad_input():
    with pytest.raises(ParticleError, match="count"):
        ParticleSet.around(np.eye(4), 0)
    with pytest.raises(ParticleError, match="xyzrpy"):
        ParticleSet.from_xyzrpy(np.zeros((3, 5)))
