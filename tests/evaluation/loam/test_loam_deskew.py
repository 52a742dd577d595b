"""Deskew: a moving sensor's scan, corrected, matches where the points really are at the end
of the revolution (what a static scan from the end pose would measure)."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.deskew import DeskewError, ImuRotation, constant_motion

TWIST = (0.8, 0.05, 0.0, 0.0, 0.0, 0.6)  # base_link: 0.8 m/s forward, turning 0.6 rad/s


def _scan_and_truth(room, twist):
    """Points as measured (lidar frame at firing time), their fractions, and the same points
    in the lidar frame at the end of the revolution (the truth)."""
    T0 = room.pose(0.5, -1.0, yaw=0.2)
    ranges, P = room.scan(T0, twist)
    pts, times, rings = room.lidar_points(ranges)
    cols = np.rint(times / room.LIDAR.period * 1800).astype(int)
    world = np.einsum("nij,nj->ni", P[cols, :3, :3], pts) + P[cols, :3, 3]
    T_end = T0 @ room.body_motion(twist, room.LIDAR.period)[0] @ room.T_BL
    truth = (world - T_end[:3, 3]) @ T_end[:3, :3]
    return pts, times / room.LIDAR.period, truth, T0, T_end


def test_constant_motion_removes_the_distortion(room):
    pts, frac, truth, T0, T_end = _scan_and_truth(room, TWIST)
    raw = np.linalg.norm(pts - truth, axis=1)
    # the lidar's motion over the revolution, end(k-1) <- end(k)
    start = T0 @ room.body_motion(TWIST, 0.0)[0] @ room.T_BL
    T = np.linalg.inv(start) @ T_end
    fixed = np.linalg.norm(constant_motion(pts, frac, T) - truth, axis=1)
    assert raw.max() > 0.3  # 3.4 deg of turn and 8 cm of travel per revolution
    # measured: 0.6 mm worst of 0.76 m raw (translation interpolated linearly, not on the arc)
    assert fixed.max() < 0.002 and np.median(fixed) < 0.1 * np.median(raw)


def test_imu_rotation_removes_the_rotational_distortion(room):
    spin = (0.0, 0.0, 0.0, 0.0, 0.0, 0.8)  # on the spot, about base_link
    pts, frac, truth, T0, T_end = _scan_and_truth(room, spin)
    gyro = np.tile([0.0, 0.0, 0.8], (20, 1))  # 200 Hz samples of the revolution
    rot = ImuRotation(gyro, 0.005, room.LIDAR.period)
    np.testing.assert_allclose(rot.end, (np.linalg.inv(T0 @ room.T_BL) @ T_end)[:3, :3], atol=1e-9)
    start = T0 @ room.T_BL
    t_motion = (np.linalg.inv(start) @ T_end)[:3, 3]  # the LiDAR swings on a 0.12 m circle
    fixed = rot.to_end(pts, frac, t_motion)
    raw = np.linalg.norm(pts - truth, axis=1)
    err = np.linalg.norm(fixed - truth, axis=1)
    assert raw.max() > 0.5 and err.max() < 0.002
    rotation_only = np.linalg.norm(rot.to_end(pts, frac) - truth, axis=1)
    assert rotation_only.max() < 0.015  # what is left without the translation: the swing


def test_imu_rotation_holds_the_last_rate_and_checks_inputs():
    gyro = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]])
    rot = ImuRotation(gyro, 0.01, 0.03)  # the second sample is held past 0.02 s
    yaw = np.arctan2(rot.end[1, 0], rot.end[0, 0])
    assert yaw == pytest.approx(0.01 * 1.0 + 0.02 * 2.0)
    with pytest.raises(DeskewError, match=r"\(K, 3\)"):
        ImuRotation(np.zeros((0, 3)), 0.005, 0.1)
    with pytest.raises(DeskewError, match="dt and period"):
        ImuRotation(gyro, 0.0, 0.1)
