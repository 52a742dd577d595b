"""Synthetic worlds for the loop-closure tests: axis-aligned boxes ray-cast by a VLP-16-like
sensor, a drifting odometry, and the planted-loop / look-alike runs built from them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slamgym.sensors.lidar import LidarConfig

LIDAR = LidarConfig()
COLUMN_STEP = 4  # every fourth column: 450 a ring, plenty for these rooms and 4x faster
DIRS = LIDAR.directions()[:, ::COLUMN_STEP]  # (rings, columns, 3) sensor frame
T_BL = np.eye(4)
T_BL[:3, 3] = [0.12, 0.0, 0.8]  # base_link<-lidar, as on the robot

# an asymmetric room 24 x 13 x 5 m: pillars and a block nowhere mirrored
ROOM = (np.array([-10.0, -6.0, -0.1]), np.array([14.0, 7.0, 5.0]))
OBSTACLES = [
    (np.array([3.0, 2.0, -0.1]), np.array([3.6, 2.6, 5.0])),
    (np.array([-4.0, -3.5, -0.1]), np.array([-3.4, -2.9, 5.0])),
    (np.array([8.0, -5.9, -0.1]), np.array([11.0, -4.0, 1.5])),
    (np.array([-9.9, 3.0, -0.1]), np.array([-8.0, 6.9, 2.5])),
    (np.array([0.0, 5.0, -0.1]), np.array([0.5, 6.9, 3.0])),
]
# a room that looks the same after a half turn about its centre (0, 0): a look-alike of every
# place at its point reflection
SYM_ROOM = (np.array([-15.0, -5.0, -0.1]), np.array([15.0, 5.0, 4.0]))
_half = [
    (np.array([-9.0, 1.0, -0.1]), np.array([-8.4, 1.6, 4.0])),
    (np.array([-4.0, -4.9, -0.1]), np.array([-1.0, -3.5, 1.5])),
    (np.array([-13.0, 2.5, -0.1]), np.array([-11.0, 4.9, 2.0])),
]
SYM_OBSTACLES = _half + [
    (np.array([-hi[0], -hi[1], lo[2]]), np.array([-lo[0], -lo[1], hi[2]])) for lo, hi in _half
]


def pose2d(x, y, yaw, z=0.0):
    T = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [x, y, z]
    return T


def cast(T_world_base, room=ROOM, obstacles=OBSTACLES, noise=0.01, rng=None):
    """(rings, columns) ranges of one scan from base_link pose ``T_world_base`` (a static
    scan: every column from the same pose)."""
    T = T_world_base @ T_BL
    d = DIRS @ T[:3, :3].T
    o = np.broadcast_to(T[:3, 3], d.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        lo, hi = room
        far = np.where(d > 0, (hi - o) / d, np.where(d < 0, (lo - o) / d, np.inf))
        ranges = far.min(axis=-1)
        for lo, hi in obstacles:  # slab test
            t1, t2 = (lo - o) / d, (hi - o) / d
            near = np.nanmax(np.minimum(t1, t2), axis=-1)
            exit_ = np.nanmin(np.maximum(t1, t2), axis=-1)
            hit = (exit_ >= near) & (near > 0)
            ranges = np.where(hit, np.minimum(ranges, near), ranges)
    if rng is not None:
        ranges = ranges + rng.normal(0.0, noise, ranges.shape)
    ranges = np.where(ranges < LIDAR.max_range, ranges, 0.0)
    return ranges.astype(np.float32)


def points_of(ranges):
    """The driver's conversion for these scans; every point stamped at the scan's end (the
    scans are cast from one pose, so there is nothing to deskew)."""
    rows, cols = np.nonzero(ranges > 0)
    pts = DIRS[rows, cols] * ranges[rows, cols, None].astype(float)
    return pts, np.full(len(rows), LIDAR.period), rows


def scan_points_base(T_world_base, **kw):
    """One scan's points in base_link."""
    pts, _, _ = points_of(cast(T_world_base, **kw))
    return pts @ T_BL[:3, :3].T + T_BL[:3, 3]


def drifted(truth, yaw_bias_per_m=0.01, scale=1.02):
    """Odometry of a true base_link path (N, 4, 4): each step's translation scaled by
    ``scale``, each step's heading off by ``yaw_bias_per_m`` rad per metre."""
    out = [truth[0].copy()]
    for a, b in zip(truth[:-1], truth[1:]):
        rel = np.linalg.inv(a) @ b
        step = np.linalg.norm(rel[:3, 3])
        rel[:3, 3] *= scale
        out.append(out[-1] @ rel @ pose2d(0.0, 0.0, yaw_bias_per_m * step))
    return np.array(out)


def path(waypoints, step=0.2):
    """base_link poses every ``step`` m along straight segments between (x, y) waypoints,
    heading along each segment, turning on the spot (10 deg steps) at the corners."""
    poses = []
    for (x0, y0), (x1, y1) in zip(waypoints[:-1], waypoints[1:]):
        yaw = math.atan2(y1 - y0, x1 - x0)
        if not poses:
            poses.append(pose2d(x0, y0, yaw))
        prev = math.atan2(poses[-1][1, 0], poses[-1][0, 0])
        turn = (yaw - prev + math.pi) % (2 * math.pi) - math.pi
        for k in range(1, int(abs(turn) / math.radians(10)) + 1):
            poses.append(pose2d(x0, y0, prev + math.copysign(math.radians(10) * k, turn)))
        n = max(1, int(round(math.hypot(x1 - x0, y1 - y0) / step)))
        for k in range(1, n + 1):
            poses.append(pose2d(x0 + k / n * (x1 - x0), y0 + k / n * (y1 - y0), yaw))
    return np.array(poses)


@pytest.fixture(scope="session")
def world():
    """The helpers above, for the tests (test directories are not packages)."""
    import types

    return types.SimpleNamespace(
        T_BL=T_BL,
        LIDAR=LIDAR,
        ROOM=ROOM,
        OBSTACLES=OBSTACLES,
        SYM_ROOM=SYM_ROOM,
        SYM_OBSTACLES=SYM_OBSTACLES,
        pose2d=pose2d,
        cast=cast,
        points_of=points_of,
        scan_points_base=scan_points_base,
        drifted=drifted,
        path=path,
    )
