"""Feature extraction: sharp points on the room's vertical edges, flat points on the floor,
spread over the rings' sub-regions."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.features import (
    FeatureError,
    extract_features,
    voxel_centroids,
)
from slamgym.evaluation.frontends.loam.ground import extract_ground
from slamgym.evaluation.frontends.loam.projection import project
from slamgym.evaluation.frontends.loam.segmentation import segment


def _vertical_edges(room):
    lo, hi = room.ROOM[0][:2], room.ROOM[1][:2]
    edges = [(x, y) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]
    for blo, bhi in room.BOXES:
        edges += [(x, y) for x in (blo[0], bhi[0]) for y in (blo[1], bhi[1])]
    return np.array(edges)


@pytest.fixture(scope="module")
def scene(room):
    T = room.pose(-1.0, 0.5, yaw=0.4)
    ranges, P = room.scan(T, noise=0.02, rng=np.random.default_rng(2))
    im = project(*room.lidar_points(ranges), 16, 1800, room.LIDAR.period)
    ground = extract_ground(im)
    feats = extract_features(im, ground, segment(im, ground).keep)
    world = np.einsum("ij,rcj->rci", T[:3, :3] @ room.T_BL[:3, :3], im.xyz) + (T @ room.T_BL)[:3, 3]
    return im, ground, feats, world


def test_sharp_points_lie_on_vertical_edges(room, scene):
    im, _, feats, world = scene
    sharp = world[feats.sharp]
    assert len(sharp) >= 40
    d = np.linalg.norm(sharp[:, None, :2] - _vertical_edges(room)[None], axis=-1).min(axis=1)
    # measured: 74 % within 10 cm of a vertical box or room edge; the rest on box tops
    assert np.mean(d < 0.1) > 0.6
    assert np.isin(feats.sharp[1], feats.less_sharp[1]).all()
    assert len(feats.less_sharp[0]) > len(feats.sharp[0])


def test_less_flat_is_every_non_edge_point(room, scene):
    im, ground, feats, world = scene
    rows, cols = feats.less_flat
    assert ground[feats.less_flat].any() and (~ground[feats.less_flat]).any()  # floor and walls
    edge = set(zip(*feats.less_sharp))
    assert not edge & set(zip(rows.tolist(), cols.tolist()))
    cells = np.c_[rows, np.floor(im.xyz[rows, cols] / 0.2).astype(int)]
    assert len(np.unique(cells, axis=0)) < 0.5 * len(
        rows
    )  # measured 0.34: not thinned here (voxel_centroids)


def test_voxel_centroids_are_the_mean_of_each_ring_and_cube():
    xyz = np.array([[0.01, 0.01, 0.01], [0.09, 0.05, 0.03], [0.15, 0.0, 0.0], [0.05, 0.05, 0.05]])
    rings = np.array([3, 3, 3, 4])  # the last shares the first cube, on another ring
    c, r = voxel_centroids(xyz, rings, 0.1)
    got = {(int(ri), tuple(np.round(ci, 6))): 1 for ci, ri in zip(c, r)}
    assert got == {(3, (0.05, 0.03, 0.02)): 1, (3, (0.15, 0.0, 0.0)): 1, (4, (0.05, 0.05, 0.05)): 1}
    assert voxel_centroids(np.zeros((0, 3)), np.zeros(0, int), 0.2)[0].shape == (0, 3)
    with pytest.raises(FeatureError, match="voxel size"):
        voxel_centroids(xyz, rings, 0.0)


def test_wall_points_are_flat_points_off_the_floor(room, scene):
    im, ground, _, world = scene
    feats = extract_features(im, ground, segment(im, ground).keep, n_wall=4)
    rows, cols = feats.wall
    assert len(rows) > 100  # measured: 269 of at most 16 rings x 6 regions x 4
    assert len(rows) <= 16 * 6 * 4 and not ground[feats.wall].any()
    assert np.all(feats.curvature[feats.wall] < 0.1)
    assert len(extract_features(im, ground, segment(im, ground).keep).wall[0]) == 0  # off


def test_outliers_are_dropped_returns_of_the_upper_rings(room, scene):
    im, ground, feats, world = scene
    rows, cols = feats.outlier
    assert (rows >= 8).all() and (cols % 5 == 0).all() and not ground[feats.outlier].any()


def test_flat_points_are_floor_and_spread_over_regions(room, scene):
    im, ground, feats, world = scene
    assert ground[feats.flat].all()
    # ground is what the slope test accepts: a few wall-foot returns up to ~0.25 m (see
    # test_loam_ground), the rest on the floor
    z = np.abs(world[feats.flat][:, 2])
    assert z.max() < 0.3 and np.mean(z < 0.05) > 0.9
    rows, cols = feats.flat
    # at most 4 per sub-region: at most 24 per ring, on every ring that sees the floor
    per_ring = np.bincount(rows, minlength=16)
    assert per_ring.max() <= 24 and (per_ring[:6] >= 12).all()
    srow, scol = feats.sharp
    assert np.bincount(srow, minlength=16).max() <= 12  # 2 per sub-region
    # picks are spaced: no two sharp points side by side on a ring
    for r in np.unique(srow):
        c = np.sort(scol[srow == r])
        assert (np.diff(c) > 1).all()


def test_bad_parameters_are_named(room, scene):
    im, ground, _, _ = scene
    with pytest.raises(FeatureError, match="must match"):
        extract_features(im, ground[:8], ground)
    with pytest.raises(FeatureError, match="n_sharp <= n_less_sharp"):
        extract_features(im, ground, ground, n_sharp=30, n_less_sharp=20)
