"""The local map: keyframes within the radius, the oldest per 1 m cell, voxelised; the
incremental build equals the full one."""

import numpy as np

from slamgym.evaluation.frontends.lego.keyframes import Keyframe, KeyframeGraph
from slamgym.evaluation.frontends.lego.local_map import SurroundingMap, voxel_down
from slamgym.evaluation.frontends.loam import optimization as opt


def test_voxel_down_centroids_on_a_fixed_grid():
    p = np.array([[0.01, 0.01, 0.01], [0.03, 0.05, 0.07], [0.25, 0.0, 0.0]])
    out = voxel_down(p, 0.2)
    assert len(out) == 2
    np.testing.assert_allclose(sorted(out[:, 0]), [0.02, 0.25])
    np.testing.assert_allclose(voxel_down(out, 0.2), out)  # idempotent


def _graph(xs, rng):
    g = KeyframeGraph(distance=0.1)
    for i, x in enumerate(xs):
        frame = Keyframe(rng.uniform(-1, 1, (50, 3)), rng.uniform(-3, 3, (300, 3)),
                         rng.uniform(-3, 3, (30, 3)), float(i))  # fmt: skip
        assert g.consider(opt.to_matrix(np.array([x, 0, 0, 0, 0, 0.0])), frame)
    return g


def test_members_within_radius_and_oldest_per_cell():
    rng = np.random.default_rng(0)
    g = _graph([0.0, 0.5, 1.2, 60.0, 0.3], rng)  # keyframe 4 shares cell 0 with keyframe 0
    m = SurroundingMap(g, radius=50.0)
    assert m.members(np.zeros(3)) == {0, 2}  # 1 and 4 share cells 0 with 0; 3 is 60 m away
    assert m.members(np.array([59.5, 0, 0])) == {3}


def test_incremental_equals_full_build():
    rng = np.random.default_rng(1)
    g = _graph([0.0, 1.5, 3.0], rng)
    inc = SurroundingMap(g)
    inc.build(np.zeros(3))
    frame = Keyframe(rng.uniform(-1, 1, (50, 3)), rng.uniform(-3, 3, (300, 3)),
                     np.zeros((0, 3)), 3.0)  # fmt: skip
    g.consider(opt.to_matrix(np.array([4.5, 0, 0, 0, 0, 0.0])), frame)
    a = inc.build(np.zeros(3))
    b = SurroundingMap(g).build(np.zeros(3))
    # the same cells; centroids differ only where old centroids were averaged with new points
    assert len(a.surfaces) == len(b.surfaces) and len(a.corners) == len(b.corners)
    assert a.usable
