"""Scan Context: yaw recovery, heading-invariant ring key, retrieval of the right place."""

import math

import numpy as np
import pytest

from slamgym.evaluation.frontends.pgo.scan_context import (
    ScanContext,
    ScanContextDatabase,
    ScanContextError,
)

SC = ScanContext()


def _wrap_deg(a):
    return abs(math.degrees((a + math.pi) % (2 * math.pi) - math.pi))


@pytest.mark.parametrize("yaw_deg", [0.0, 37.0, 90.0, -123.0, 179.0])
def test_yaw_between_two_headings_at_one_place(world, yaw_deg):
    here = world.scan_points_base(world.pose2d(-2.0, 1.0, 0.3))
    turned = world.scan_points_base(world.pose2d(-2.0, 1.0, 0.3 + math.radians(yaw_deg)))
    dist, yaw = SC.distance(SC.describe(turned), SC.describe(here))
    # one sector is 6 deg: the shift is found to within it
    assert _wrap_deg(yaw - math.radians(yaw_deg)) <= 6.0
    assert dist < 0.25
    ring_here = ScanContext.ring_key(SC.describe(here))
    ring_turned = ScanContext.ring_key(SC.describe(turned))
    assert np.abs(ring_here - ring_turned).max() < 0.1  # heading-invariant up to binning


def test_a_different_place_is_farther_than_the_same_place_turned(world):
    a = SC.describe(world.scan_points_base(world.pose2d(-6.0, -1.0, 0.0)))
    a_turned = SC.describe(world.scan_points_base(world.pose2d(-6.0, -1.0, 2.0)))
    b = SC.describe(world.scan_points_base(world.pose2d(8.0, 3.0, 0.0)))
    same, _ = SC.distance(a_turned, a)
    other, _ = SC.distance(b, a)
    assert other > same + 0.1


def test_database_finds_the_revisited_place(world):
    db = ScanContextDatabase(SC)
    places = [(-6.0, -1.0), (-2.0, -1.0), (2.0, -1.0), (6.0, -1.0), (6.0, 4.0), (-6.0, 4.0)]
    for i, (x, y) in enumerate(places):
        db.add(i, SC.describe(world.scan_points_base(world.pose2d(x, y, 0.0))))
    query = SC.describe(world.scan_points_base(world.pose2d(2.3, -0.8, math.pi / 2)))
    best = db.search(query, top_k=6)
    assert best[0][0] == 2
    assert _wrap_deg(best[0][2] - math.pi / 2) <= 12.0
    assert db.search(query, allowed={0, 5}, top_k=6)[0][0] in {0, 5}
    assert db.search(query, allowed=set()) == []


def test_bad_input_is_named():
    with pytest.raises(ScanContextError, match="num_rings"):
        ScanContext(num_rings=0)
    with pytest.raises(ScanContextError, match="max_radius"):
        ScanContext(max_radius=-1.0)
    with pytest.raises(ScanContextError, match=r"\(M, 3\)"):
        SC.describe(np.zeros((5, 2)))
    with pytest.raises(ScanContextError, match="descriptors"):
        SC.distance(np.zeros((20, 60)), np.zeros((10, 60)))
