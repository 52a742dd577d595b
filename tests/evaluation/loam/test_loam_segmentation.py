"""Segmentation: clusters do not straddle depth jumps; objects are kept, specks dropped.

With LeGO-LOAM's 60 deg criterion and 0.2 deg columns, a face seen more than ~30 deg off its
normal does not join along the ring (beta < 60 deg), so it falls apart into column-wise
clusters that are kept by the "spans 3 rings" rule; that is the method, not a defect.
"""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.ground import extract_ground
from slamgym.evaluation.frontends.loam.projection import project
from slamgym.evaluation.frontends.loam.segmentation import SegmentationError, segment

SPECK = (np.array([2.0, -0.02, 0.75]), np.array([2.04, 0.02, 0.85]))  # 4 cm, in mid air


def _world_hits(room, T, boxes):
    ranges, P = room.scan(T, boxes=boxes)
    d = np.einsum("cij,rcj->rci", P[:, :3, :3], room.DIRS)
    return ranges, P[None, :, :3, 3] + d * ranges[..., None]


def _inside(x, box, pad=1e-3):
    lo, hi = box
    return np.all((x >= lo - pad) & (x <= hi + pad), axis=-1)


def test_pillars_are_kept_apart_from_the_walls_and_a_speck_is_dropped(room):
    boxes = [*room.BOXES, SPECK]
    T = room.pose()
    ranges, hits = _world_hits(room, T, boxes)
    noisy = ranges + np.random.default_rng(1).normal(0, 0.02, ranges.shape).astype(np.float32)
    im = project(*room.lidar_points(noisy), 16, 1800, room.LIDAR.period)
    seg = segment(im, extract_ground(im))
    for pillar in room.BOXES[:4]:
        on = _inside(hits, pillar) & im.valid
        assert on.sum() > 40
        assert seg.keep[on].mean() > 0.9
        for label in np.unique(seg.labels[on & seg.keep]):
            members = seg.labels == label
            assert on[members].mean() > 0.95  # not merged with the wall behind
    speck = _inside(hits, SPECK) & im.valid
    assert 5 <= speck.sum() < 30  # seen, by two rings
    assert not seg.keep[speck].any()
    assert seg.n_clusters >= 5


def test_ground_is_not_clustered(room):
    ranges, _ = room.scan(room.pose(1.0, 1.0))
    im = project(*room.lidar_points(ranges), 16, 1800, room.LIDAR.period)
    ground = extract_ground(im)
    seg = segment(im, ground)
    assert (seg.labels[ground] == -1).all() and not seg.keep[ground].any()
    assert seg.keep[~ground & im.valid].mean() > 0.95  # walls and boxes, no noise here


def test_bad_inputs_are_named(room):
    ranges, _ = room.scan(room.pose())
    im = project(*room.lidar_points(ranges), 16, 1800, room.LIDAR.period)
    with pytest.raises(SegmentationError, match="ground mask"):
        segment(im, np.zeros((16, 10), bool))
    with pytest.raises(SegmentationError, match="theta_deg"):
        segment(im, extract_ground(im), theta_deg=95.0)
