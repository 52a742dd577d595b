"""Projection: the driver's points back into the (rings, columns) range image."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.projection import ProjectionError, project


def test_points_land_on_their_ring_and_column(room):
    ranges, _ = room.scan(room.pose(1.0, -0.5, yaw=0.3))
    ranges[3, 100:140] = 0.0  # a gap: no returns there
    pts, times, rings = room.lidar_points(ranges)
    im = project(pts, times, rings, 16, 1800, room.LIDAR.period)
    assert im.shape == (16, 1800)
    np.testing.assert_allclose(im.range, ranges, rtol=1e-6, atol=1e-6)
    assert not im.valid[3, 100:140].any() and im.valid.sum() == len(pts)
    np.testing.assert_allclose(im.xyz[5, 900], room.DIRS[5, 900] * ranges[5, 900], rtol=1e-6)
    np.testing.assert_allclose(im.fraction * room.LIDAR.period, room.TIMES, atol=1e-12)


def test_mount_rotation_is_applied():
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # yawed 90 deg
    im = project(np.array([[2.0, 0.0, 0.5]]), np.array([0.05]), np.array([4]), 16, 1800, 0.1, R)
    np.testing.assert_allclose(im.xyz[4, 900], [0.0, 2.0, 0.5])
    assert im.range[4, 900] == pytest.approx(np.sqrt(4.25))


@pytest.mark.parametrize(
    ("times", "rings", "match"),
    [([0.1], [0], "firing times"), ([-0.01], [0], "firing times"), ([0.0], [16], "rings")],
)
def test_out_of_range_inputs_are_named(times, rings, match):
    with pytest.raises(ProjectionError, match=match):
        project(np.ones((1, 3)), np.array(times), np.array(rings), 16, 1800, 0.1)


def test_bad_shapes_are_named():
    with pytest.raises(ProjectionError, match=r"\(M, 3\)"):
        project(np.ones((4, 2)), np.zeros(4), np.zeros(4, int), 16, 1800, 0.1)
    with pytest.raises(ProjectionError, match="times"):
        project(np.ones((4, 3)), np.zeros(3), np.zeros(4, int), 16, 1800, 0.1)
