"""Ground extraction: the floor of the lower rings, nothing else."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.loam.ground import GroundError, extract_ground
from slamgym.evaluation.frontends.loam.projection import project


def _image(room, T, noise=0.02, seed=0):
    ranges, P = room.scan(T, noise=noise, rng=np.random.default_rng(seed))
    im = project(*room.lidar_points(ranges), 16, 1800, room.LIDAR.period)
    # where each pixel really is: world z of the noise-free hit
    true, _ = room.scan(T)
    d = np.einsum("cij,rcj->rci", P[:, :3, :3], room.DIRS)
    z = P[None, :, 2, 3] + d[..., 2] * true
    return im, z


def test_floor_points_are_ground_and_walls_are_not(room):
    im, z = _image(room, room.pose(-2.0, 1.0, yaw=0.7))
    ground = extract_ground(im)
    floor = im.valid & (np.abs(z) < 1e-4)
    assert not ground[8:].any()  # only the lower rings are examined
    # a return on the foot of a wall or box next to a floor return of the ring below passes
    # the slope test when the two are far enough apart (measured: 954 of 10,835 ground
    # points, up to 0.25 m high, at the far walls); nothing higher up
    assert np.all(z[ground] < 0.3)
    assert np.count_nonzero(ground & ~floor) < 0.1 * np.count_nonzero(ground)
    lower = floor[:8]
    assert np.count_nonzero(ground[:8] & lower) > 0.95 * np.count_nonzero(lower)


def test_a_tilted_robot_sees_a_tilted_floor_as_no_ground(room):
    im, _ = _image(room, room.pose(pitch=np.radians(15.0)), noise=0.0)
    ground = extract_ground(im, max_angle_deg=10.0)
    level, _ = _image(room, room.pose(), noise=0.0)
    assert ground.sum() < 0.6 * extract_ground(level).sum()
    assert extract_ground(im, max_angle_deg=20.0).sum() > 1.3 * ground.sum()


def test_bad_parameters_are_named(room):
    im, _ = _image(room, room.pose(), noise=0.0)
    with pytest.raises(GroundError, match="ring_pairs"):
        extract_ground(im, ring_pairs=16)
    with pytest.raises(GroundError, match="max_angle_deg"):
        extract_ground(im, max_angle_deg=0.0)
