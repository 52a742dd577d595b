"""IMU attitude blending: roll and pitch move by the weight towards the IMU's, yaw does not."""

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.lego.attitude import blend, up_in_scan
from slamgym.evaluation.frontends.loam import optimization as opt


def test_up_from_a_level_and_a_pitched_imu():
    np.testing.assert_allclose(up_in_scan([1, 0, 0, 0], np.eye(3)), [0, 0, 1], atol=1e-12)
    q = Rotation.from_euler("y", 0.1).as_quat()  # x y z w: pitched 0.1 rad
    up = up_in_scan([q[3], q[0], q[1], q[2]], np.eye(3))
    np.testing.assert_allclose(up, [-np.sin(0.1), 0, np.cos(0.1)], atol=1e-12)


def test_blend_moves_tilt_by_the_weight_and_keeps_yaw():
    true_up = np.array([0.0, 0.0, 1.0])
    pose = opt.to_matrix(np.array([1.0, 2.0, 0.0, 0.02, -0.03, 0.7]))  # tilted by error
    level = opt.to_matrix(np.array([1.0, 2.0, 0.0, 0.0, 0.0, 0.7]))
    up_scan = level[:3, :3].T @ true_up  # what a perfect IMU says
    out = blend(pose, up_scan, true_up, 0.5)
    x0, x1 = opt.from_matrix(pose), opt.from_matrix(out)
    np.testing.assert_allclose(
        x1[[opt.ROLL, opt.PITCH]], 0.5 * x0[[opt.ROLL, opt.PITCH]], atol=2e-4
    )
    assert abs(x1[opt.YAW] - 0.7) < 1e-3
    np.testing.assert_array_equal(out[:3, 3], pose[:3, 3])
    full = blend(pose, up_scan, true_up, 1.0)
    np.testing.assert_allclose(full[:3, :3] @ up_scan, true_up, atol=1e-12)  # level
    # the least rotation that levels it: yaw moves by the tilts' product, not to 1e-9
    np.testing.assert_allclose(full[:3, :3], level[:3, :3], atol=1e-3)
