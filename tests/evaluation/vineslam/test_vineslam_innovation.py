"""The wheel-and-gyro increment: translation from the wheels, roll/pitch from the gyro, yaw
blended with the gyro's weight growing with the disagreement (VineSLAM's)."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.vineslam_pf.innovation import (
    gyro_rotation,
    wheel_gyro_increment,
    yaw_weight,
)


def _wheel(dx, dy, yaw):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T[:2, 3] = dx, dy
    return T


def _ypr(T):
    return Rotation.from_matrix(T[:3, :3]).as_euler("ZYX")


def test_gyro_rotation_integrates_the_samples():
    gyro = np.tile([0.1, -0.2, 0.5], (20, 1))  # rad/s, 20 samples of 5 ms
    R = gyro_rotation(gyro, 0.005)
    np.testing.assert_allclose(Rotation.from_matrix(R).as_rotvec(), [0.01, -0.02, 0.05], atol=1e-12)
    np.testing.assert_allclose(gyro_rotation(np.zeros((3, 3)), 0.005), np.eye(3), atol=0)


def test_yaw_weight_steps():
    assert yaw_weight(math.radians(0.2)) == 0.5
    assert yaw_weight(-math.radians(1.0)) == 0.8
    assert yaw_weight(math.radians(3.0)) == 1.0


def test_increment_takes_translation_from_wheels_and_roll_pitch_from_gyro():
    g = Rotation.from_euler("ZYX", [0.011, 0.004, -0.003]).as_matrix()
    out = wheel_gyro_increment(_wheel(0.08, 0.001, 0.010), g)
    np.testing.assert_allclose(out[:3, 3], [0.08, 0.001, 0.0])
    yaw, pitch, roll = _ypr(out)
    assert pitch == pytest.approx(0.004) and roll == pytest.approx(-0.003)
    # 0.06 deg apart: an even mean
    assert yaw == pytest.approx(0.0105, abs=1e-9)


def test_skidding_wheel_yaw_is_replaced_by_the_gyro():
    # the wheels say 0.7 deg right, the body turned 0.13 deg left (the uneven floor's start)
    g = Rotation.from_euler("z", math.radians(0.13)).as_matrix()
    out = wheel_gyro_increment(_wheel(0.01, 0.0, math.radians(-0.66)), g)
    assert math.degrees(_ypr(out)[0]) == pytest.approx(0.8 * 0.13 - 0.2 * 0.66, abs=1e-4)
    g = Rotation.from_euler("z", math.radians(1.0)).as_matrix()
    out = wheel_gyro_increment(_wheel(0.01, 0.0, math.radians(-1.0)), g)
    assert math.degrees(_ypr(out)[0]) == pytest.approx(1.0, abs=1e-9)  # 2 deg apart: the gyro


def test_increment_rejects_bad_shapes():
    with pytest.raises(ValueError, match="wheel must be 4x4 and gyro_rot 3x3"):
        wheel_gyro_increment(np.eye(3), np.eye(3))
