"""Integration: scan-frame motions chained, reported for base_link."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam import optimization as opt
from slamgym.evaluation.frontends.loam.integration import IntegrationError, PoseIntegrator


def test_chain_and_base_link_conversion(room):
    t_bl = room.T_BL[:3, 3]
    integ = PoseIntegrator(t_bl)
    np.testing.assert_array_equal(integ.base_pose, np.eye(4))
    # base_link turns on the spot: the LiDAR, 0.12 m ahead, swings on a circle
    base_step = room.pose(yaw=np.radians(10.0))
    lidar_step = np.linalg.inv(room.T_BL) @ base_step @ room.T_BL
    for _ in range(9):
        out = integ.add(lidar_step)
    assert np.linalg.norm(integ.pose[:3, 3]) > 0.1  # the LiDAR moved
    np.testing.assert_allclose(out[:3, 3], 0.0, atol=1e-12)  # base_link did not
    assert np.degrees(opt.from_matrix(out)[opt.YAW]) == pytest.approx(90.0)


def test_non_rigid_motion_is_refused():
    integ = PoseIntegrator(np.zeros(3))
    with pytest.raises(IntegrationError, match="orthonormal"):
        integ.add(np.diag([1.0, 1.0, 1.1, 1.0]))
    with pytest.raises(IntegrationError, match="finite 4x4"):
        integ.add(np.full((4, 4), np.nan))
