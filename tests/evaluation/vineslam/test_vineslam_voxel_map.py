"""Feature voxel map: point-to-plane and point-to-line residuals, truncation, growth."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.vineslam_pf.voxel_map import FeatureVoxelMap, VoxelMapError


def test_plane_residual_ignores_in_plane_offsets():
    rng = np.random.default_rng(0)
    m = FeatureVoxelMap("plane", voxel=0.3, truncation=0.3)
    floor = np.c_[rng.uniform(-3, 3, 20000), rng.uniform(-3, 3, 20000), np.full(20000, 0.1)]
    m.insert(floor)
    q = np.c_[rng.uniform(-2.9, 2.9, 500), rng.uniform(-2.9, 2.9, 500), np.full(500, 0.15)]
    np.testing.assert_allclose(m.residual(q), 0.05, atol=2e-3)
    # far above the floor: nothing mapped in that voxel
    assert np.all(m.residual(q + [0.0, 0.0, 1.0]) == pytest.approx(0.3))


def test_line_residual_and_growth():
    rng = np.random.default_rng(1)
    m = FeatureVoxelMap("line", voxel=0.3, truncation=0.3)
    z = rng.uniform(0.0, 3.0, 3000)
    m.insert(np.c_[np.full(3000, 1.0), np.full(3000, 2.0), z])  # a vertical edge
    q = np.c_[np.full(100, 1.04), np.full(100, 2.03), rng.uniform(0.1, 2.9, 100)]
    np.testing.assert_allclose(m.residual(q), 0.05, atol=3e-3)
    n = len(m)
    assert m.insert(np.array([[40.0, -30.0, 5.0]])) == 1  # the box grows to take it
    assert len(m) == n + 1


def test_bad_input():
    with pytest.raises(VoxelMapError, match="kind"):
        FeatureVoxelMap("cube")
    with pytest.raises(VoxelMapError, match="points"):
        FeatureVoxelMap("plane").insert(np.zeros((3, 2)))
