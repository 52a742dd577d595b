"""transformFusion: the mapped pose composed with the odometry since the mapping."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.lego.fusion import FusionError, TransformFusion
from slamgym.evaluation.frontends.loam import optimization as opt


def test_identity_until_mapped_then_composes():
    f = TransformFusion()
    odom = opt.to_matrix(np.array([1.0, 0.5, 0.0, 0.0, 0.0, 0.2]))
    np.testing.assert_allclose(f.fuse(odom), odom)
    mapped = opt.to_matrix(np.array([1.1, 0.4, 0.02, 0.0, 0.01, 0.25]))
    f.mapped(mapped, odom)
    np.testing.assert_allclose(f.fuse(odom), mapped, atol=1e-12)
    step = opt.to_matrix(np.array([0.08, 0.0, 0.0, 0.0, 0.0, 0.01]))  # odometry since
    np.testing.assert_allclose(f.fuse(odom @ step), mapped @ step, atol=1e-12)


def test_rejects_non_poses():
    with pytest.raises(FusionError, match="4x4"):
        TransformFusion().fuse(np.eye(3))


def test_rejects_a_non_finite_odometry_pose():
    bad = np.eye(4)
    bad[2, 3] = np.nan
    with pytest.raises(FusionError, match="odometry pose is not finite"):
        TransformFusion().fuse(bad)
    with pytest.raises(FusionError, match="mapped pose is not finite"):
        TransformFusion().mapped(bad, np.eye(4))
