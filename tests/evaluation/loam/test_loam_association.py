"""Association: with the true motion, the current features land on the matched lines and
planes of the previous scan; the lines are the room's vertical edges, the planes its floor."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.association import (
    AssociationError,
    RingCloud,
    match_edges,
    match_planes,
)
from slamgym.evaluation.frontends.loam.features import extract_features
from slamgym.evaluation.frontends.loam.ground import extract_ground
from slamgym.evaluation.frontends.loam.projection import project
from slamgym.evaluation.frontends.loam.segmentation import segment


def _features(room, T, seed):
    ranges, _ = room.scan(T, noise=0.02, rng=np.random.default_rng(seed))
    im = project(*room.lidar_points(ranges), 16, 1800, room.LIDAR.period)
    ground = extract_ground(im)
    return im, extract_features(im, ground, segment(im, ground).keep)


@pytest.fixture(scope="module")
def pair(room):
    A = room.pose(0.0, 0.0, yaw=0.1)
    B = A @ room.pose(0.08, 0.01, yaw=np.radians(1.5))
    (ia, fa), (ib, fb) = _features(room, A, 3), _features(room, B, 4)
    T = np.linalg.inv(A @ room.T_BL) @ B @ room.T_BL  # lidar_A <- lidar_B
    edges = RingCloud(ia.xyz[fa.less_sharp], fa.less_sharp[0])
    planes = RingCloud(ia.xyz[fa.less_flat], fa.less_flat[0])
    sharp = ib.xyz[fb.sharp] @ T[:3, :3].T + T[:3, 3]
    flat = ib.xyz[fb.flat] @ T[:3, :3].T + T[:3, 3]
    return edges, planes, sharp, flat


def test_edges_match_vertical_lines_through_the_points(pair):
    edges, _, sharp, _ = pair
    m = match_edges(edges, sharp)
    assert len(m.index) > 0.4 * len(sharp)  # measured: 0.5
    assert np.all(np.abs(m.direction[:, 2]) >= 0.95)
    r = sharp[m.index] - m.point
    r -= np.einsum("ij,ij->i", r, m.direction)[:, None] * m.direction
    dist = np.linalg.norm(r, axis=1)
    assert np.median(dist) < 0.03  # 2 cm range noise


def test_planes_are_the_floor(pair):
    _, planes, _, flat = pair
    m = match_planes(planes, flat)
    # measured 0.66: far out the next ring's floor points are more than max_dist = 1 m away
    assert len(m.index) > 0.5 * len(flat)
    tilt = np.degrees(np.arccos(np.abs(m.normal[:, 2])))
    assert np.median(tilt) < 2.0
    dist = np.abs(np.einsum("ij,ij->i", m.normal, flat[m.index]) + m.d)
    assert np.median(dist) < 0.01
    # the floor is 0.8 m below the LiDAR: n . x + d = 0 at z = -0.8 (measured median 0.81:
    # the wall-foot returns that pass as ground lift a few fits)
    level = np.abs(m.normal[:, 2]) > 0.999
    assert np.median(np.abs(m.d[level] / m.normal[level, 2])) == pytest.approx(0.8, abs=0.02)


def test_wall_planes_are_vertical(room, pair):
    """match_planes with max_level 0.17 (normals within 10 deg of horizontal): the room's walls
    and pillars, for ``lidar(wall_planes=True)``; the same points as floor queries find none."""
    _, planes, _, _ = pair
    A = room.pose(0.0, 0.0, yaw=0.1)
    B = A @ room.pose(0.08, 0.01, yaw=np.radians(1.5))
    ib, _ = _features(room, B, 4)
    fb = extract_features(ib, extract_ground(ib), segment(ib, extract_ground(ib)).keep, n_wall=4)
    T = np.linalg.inv(A @ room.T_BL) @ B @ room.T_BL
    walls = ib.xyz[fb.wall] @ T[:3, :3].T + T[:3, 3]
    m = match_planes(planes, walls, 1.0, 0.0, 0.17)
    assert len(m.index) > 0.25 * len(
        walls
    )  # measured: 0.37 (2 cm noise fails the flatness test near)
    assert np.all(np.abs(m.normal[:, 2]) <= 0.17)
    dist = np.abs(np.einsum("ij,ij->i", m.normal, walls[m.index]) + m.d)
    assert np.median(dist) < 0.02  # 2 cm range noise
    assert len(match_planes(planes, walls).index) < 0.05 * len(walls)


def test_nothing_to_match_gives_no_matches_and_bad_shapes_are_named(pair):
    edges, planes, sharp, _ = pair
    assert len(match_edges(edges, sharp + [0.0, 0.0, 50.0]).index) == 0  # all too far
    assert len(match_planes(RingCloud(np.zeros((0, 3)), np.zeros(0)), sharp).index) == 0
    with pytest.raises(AssociationError, match=r"\(N, 3\)"):
        RingCloud(np.zeros((5, 2)), np.zeros(5))
