"""Synthetic VLP-16 scans of a box room with pillars, cast analytically, with known motion.

World: a 24 m x 16 m x 5 m room (floor z = 0), vertical pillars and a few boxes. The LiDAR sits
0.8 m above base_link, 0.12 m ahead of it (as on the robot). Every column is cast from the pose
the sensor has at its own firing time, so a moving sensor gives a motion-distorted scan.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends import FrontendSpec
from slamgym.sensors.lidar import LidarConfig

LIDAR = LidarConfig()
DIRS = LIDAR.directions()  # (rings, columns, 3) sensor frame
TIMES = LIDAR.column_times  # (columns,) s since scan start
T_BL = np.eye(4)
T_BL[:3, 3] = [0.12, 0.0, 0.8]  # base_link <- lidar
ROOM = (np.array([-12.0, -8.0, 0.0]), np.array([12.0, 8.0, 5.0]))
BOXES = [  # solid boxes: (lower corner, upper corner)
    (np.array([3.0, 2.0, 0.0]), np.array([3.5, 2.5, 5.0])),
    (np.array([-4.0, -3.0, 0.0]), np.array([-3.5, -2.5, 5.0])),
    (np.array([6.0, -4.0, 0.0]), np.array([6.4, -3.6, 5.0])),
    (np.array([-7.0, 4.0, 0.0]), np.array([-6.6, 4.4, 5.0])),
    (np.array([0.5, -6.0, 0.0]), np.array([2.5, -5.0, 1.5])),
    (np.array([-9.0, -5.0, 0.0]), np.array([-8.0, -2.0, 2.0])),
    (np.array([8.0, 3.0, 0.0]), np.array([10.0, 5.0, 3.0])),
]


def pose(x=0.0, y=0.0, z=0.0, roll=0.0, pitch=0.0, yaw=0.0) -> np.ndarray:
    """world <- base_link (4x4)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    T[:3, 3] = [x, y, z]
    return T


def cast(origins: np.ndarray, dirs: np.ndarray, boxes=BOXES) -> np.ndarray:
    """Ranges of rays (..., 3) from ``origins`` (..., 3) against the room and the boxes."""
    with np.errstate(divide="ignore", invalid="ignore"):
        lo, hi = ROOM
        far = np.where(
            dirs > 0, (hi - origins) / dirs, np.where(dirs < 0, (lo - origins) / dirs, np.inf)
        )
        ranges = far.min(axis=-1)
        for lo, hi in boxes:  # slab test
            t1, t2 = (lo - origins) / dirs, (hi - origins) / dirs
            near = np.nanmax(np.minimum(t1, t2), axis=-1)
            exit_ = np.nanmin(np.maximum(t1, t2), axis=-1)
            hit = (exit_ >= near) & (near > 0)
            ranges = np.where(hit, np.minimum(ranges, near), ranges)
    return ranges


def column_poses(T_start: np.ndarray, twist, period: float = LIDAR.period) -> np.ndarray:
    """world <- lidar (C, 4, 4) at each column's firing time, base_link moving from ``T_start``
    with the constant body twist (vx, vy, vz, wx, wy, wz) (m/s, rad/s)."""
    return T_start @ body_motion(twist, TIMES) @ T_BL


def body_motion(twist, t) -> np.ndarray:
    """base_link(0) <- base_link(t) (N, 4, 4) for a constant body twist: the SE(3)
    exponential, R = Exp(w t), p = V v t with V = I + (1 - cos a)/a^2 K + (a - sin a)/a^3 K^2."""
    twist = np.asarray(twist, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    v, w = twist[:3], twist[3:]
    a = np.linalg.norm(w) * t
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    Kt = K[None] * t[:, None, None]
    Kt2 = Kt @ Kt
    with np.errstate(divide="ignore", invalid="ignore"):
        c1 = np.where(a > 1e-9, (1 - np.cos(a)) / a**2, 0.5)
        c2 = np.where(a > 1e-9, (a - np.sin(a)) / a**3, 1.0 / 6.0)
        s1 = np.where(a > 1e-9, np.sin(a) / a, 1.0)
    eye = np.eye(3)[None]
    T = np.tile(np.eye(4), (len(t), 1, 1))
    T[:, :3, :3] = eye + s1[:, None, None] * Kt + c1[:, None, None] * Kt2
    V = eye + c1[:, None, None] * Kt + c2[:, None, None] * Kt2
    T[:, :3, 3] = (V @ v) * t[:, None]
    return T


def scan(T_start, twist=(0, 0, 0, 0, 0, 0), noise=0.0, rng=None, boxes=BOXES):
    """Ranges (16, 1800) float32 of one revolution, and the column poses (world <- lidar)."""
    P = column_poses(T_start, twist)
    d = np.einsum("cij,rcj->rci", P[:, :3, :3], DIRS)
    o = np.broadcast_to(P[:, :3, 3], d.shape)
    ranges = cast(o, d, boxes)
    if noise:
        ranges = ranges + rng.normal(0.0, noise, ranges.shape)
    ranges = np.where((ranges >= LIDAR.min_range) & (ranges <= LIDAR.max_range), ranges, 0.0)
    return ranges.astype(np.float32), P


def lidar_points(ranges):
    rows, cols = np.nonzero(ranges > 0)
    return DIRS[rows, cols] * ranges[rows, cols, None].astype(float), TIMES[cols], rows


SPEC = FrontendSpec.nominal({"lidar": T_BL, "imu": np.eye(4)}, lidar_points)


class Room:
    """The helpers as one fixture (test directories here are not packages)."""

    LIDAR, DIRS, TIMES, T_BL, SPEC, BOXES, ROOM = LIDAR, DIRS, TIMES, T_BL, SPEC, BOXES, ROOM
    pose = staticmethod(pose)
    scan = staticmethod(scan)
    cast = staticmethod(cast)
    body_motion = staticmethod(body_motion)
    lidar_points = staticmethod(lidar_points)

    @staticmethod
    def rot_deg(R: np.ndarray) -> float:
        return math.degrees(np.linalg.norm(Rotation.from_matrix(R).as_rotvec()))


@pytest.fixture(scope="session")
def room():
    return Room
