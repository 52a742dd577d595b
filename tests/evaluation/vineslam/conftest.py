"""A synthetic scene for the VineSLAM tests: a non-symmetric box room with a pillar and a
crate, cast analytically with the real VLP-16 geometry (directions, firing times)."""

from __future__ import annotations

import numpy as np
import pytest

from slamgym.evaluation.frontends.vineslam_pf.features import extract_features
from slamgym.evaluation.frontends.vineslam_pf.semiplanes import fit_semiplanes
from slamgym.sensors.lidar import LidarConfig

# room: walls x = -6 / +8, y = -5 / +4, floor z = 0, ceiling z = 4 (base_link frame at the
# room origin, z up); boxes (lo, hi) inside it
ROOM_LO, ROOM_HI = np.array([-6.0, -5.0, 0.0]), np.array([8.0, 4.0, 4.0])
BOXES = [
    (np.array([2.0, 1.0, 0.0]), np.array([2.6, 1.6, 4.0])),  # pillar
    (np.array([-3.5, -3.8, 0.0]), np.array([-1.5, -2.6, 1.2])),  # crate
    (np.array([4.0, -4.2, 0.0]), np.array([5.5, -3.0, 2.0])),  # machine
]
LIDAR_HEIGHT = 0.96  # m above base_link, as on the robot


ROOM = (ROOM_LO, ROOM_HI, BOXES)


def cast(origin: np.ndarray, dirs: np.ndarray, scene=ROOM) -> np.ndarray:
    """First hit (m) along unit ``dirs`` (..., 3) from ``origin`` (3,) inside ``scene``:
    (lo, hi, boxes) of an axis-aligned room and the boxes (lo, hi) in it."""
    room_lo, room_hi, boxes = scene
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / dirs
        # inside the room: the nearest exit face
        t_room = np.min(np.maximum((room_lo - origin) * inv, (room_hi - origin) * inv), -1)
        best = t_room
        for lo, hi in boxes:  # slab test
            t1, t2 = (lo - origin) * inv, (hi - origin) * inv
            t_in = np.max(np.minimum(t1, t2), -1)
            t_out = np.min(np.maximum(t1, t2), -1)
            hit = (t_in <= t_out) & (t_in > 0)
            best = np.where(hit & (t_in < best), t_in, best)
    return best


def scan(pose: np.ndarray, rng: np.random.Generator, noise: float = 0.01, scene=ROOM):
    """(points (M,3) lidar frame, times (M,), rings (M,)) of a static VLP-16 scan with the
    LiDAR at base_link pose ``pose`` (4x4 scene<-base_link) + (0, 0, LIDAR_HEIGHT)."""
    cfg = LidarConfig()
    T_bl = extrinsic()
    T = pose @ T_bl
    d_sensor = cfg.directions()
    d_room = d_sensor @ T[:3, :3].T
    r = cast(T[:3, 3], d_room, scene) + rng.normal(0.0, noise, d_room.shape[:2])
    ok = (r > cfg.min_range) & (r < cfg.max_range)
    rows, cols = np.nonzero(ok)
    return d_sensor[rows, cols] * r[rows, cols, None], cfg.column_times[cols], rows


def features(pose: np.ndarray, rng: np.random.Generator, scene=ROOM, max_range=None):
    """(corners, planars, semiplanes) in base_link of a :func:`scan` at ``pose`` in ``scene``,
    as the filter extracts them; points beyond ``max_range`` (m) dropped first."""
    pts, times, rings = scan(pose, rng, scene=scene)
    if max_range is not None:
        keep = np.linalg.norm(pts, axis=1) < max_range
        pts, times, rings = pts[keep], times[keep], rings[keep]
    c, p = extract_features(pts, times, rings, 16, 1800, 0.1, rng=rng)
    T_bl = extrinsic()
    R, t = T_bl[:3, :3], T_bl[:3, 3]
    planes = fit_semiplanes((pts @ R.T + t)[::7], rng)
    return c @ R.T + t, p @ R.T + t, planes


def extrinsic() -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = LIDAR_HEIGHT
    return T


@pytest.fixture(scope="session")
def room_scan():
    return scan


@pytest.fixture(scope="session")
def room_features():
    return features


@pytest.fixture(scope="session")
def lidar_extrinsic():
    return extrinsic()


@pytest.fixture(scope="session")
def room_cast():
    return cast
