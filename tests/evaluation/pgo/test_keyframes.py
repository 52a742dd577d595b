"""Keyframes: deskewing a scan taken while moving, submaps in the keyframe frame, the keyframe
policy and the horizontal-constraint measure."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.pgo.keyframes import (
    KeyframeError,
    KeyframePolicy,
    SubmapBuffer,
    deskew,
    floor_planes,
    ground_motion,
    moved,
    weak_direction,
)
from slamgym.evaluation.frontends.pgo.verification import cloud


def _pose(x, y, yaw):
    T = np.eye(4)
    T[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T[:2, 3] = [x, y]
    return T


def test_deskew_undoes_motion_during_the_scan():
    rng = np.random.default_rng(0)
    world = rng.uniform(-10, 10, (2000, 3))
    s = np.linspace(0.0, 1.0, len(world))  # firing fraction through the scan
    v, w = np.array([0.1, 0.02, 0.0]), 0.08  # m and rad over the whole scan
    # base_link at fraction s (constant velocity), the end pose = identity
    poses = [_pose(*(-(1 - f) * v[:2]), -(1 - f) * w) for f in s]
    seen = np.array([(np.linalg.inv(T) @ np.r_[p, 1.0])[:3] for T, p in zip(poses, world)])
    motion = np.linalg.inv(poses[0]) @ np.eye(4)  # start<-end
    fixed = deskew(seen, s, motion)
    assert np.abs(fixed - world).max() < 5e-3  # first order in the 0.08 rad turn
    assert np.abs(seen - world).max() > 0.5  # without it, points 10 m out are off by ~0.8 m


def test_submap_is_in_the_keyframe_frame():
    buf = SubmapBuffer(scans=3, voxel=0.05)
    point = np.array([[5.0, 1.0, 0.5]])  # one fixed world point seen from three poses
    for T in (_pose(0, 0, 0), _pose(1, 0, 0.1), _pose(2, 0.5, 0.2)):
        buf.add((np.linalg.inv(T) @ np.r_[point[0], 1.0])[None, :3], T)
    key = _pose(2, 0.5, 0.2)
    sub = buf.submap(key)
    expected = (np.linalg.inv(key) @ np.r_[point[0], 1.0])[:3]
    assert len(sub) == 1 and np.allclose(sub[0], expected, atol=0.05)
    assert len(buf) == 3


def test_policy_and_moved():
    policy = KeyframePolicy(distance=1.5, angle=math.radians(15))
    assert not policy.due(np.eye(4), _pose(1.0, 0.0, 0.1))
    assert policy.due(np.eye(4), _pose(1.6, 0.0, 0.0))
    assert policy.due(np.eye(4), _pose(0.0, 0.0, math.radians(16)))
    d, a = moved(_pose(1, 1, 0.2), _pose(1, 4, 0.5))
    assert math.isclose(d, 3.0) and math.isclose(a, 0.3)
    with pytest.raises(KeyframeError, match="distance"):
        KeyframePolicy(distance=0.0)


def test_weak_direction_of_a_corridor_and_a_room(world):
    corridor = (np.array([-60.0, -1.7, -0.1]), np.array([60.0, 1.7, 2.8]))
    yaw = 0.5  # the corridor runs along world x; base_link is turned by 0.5 rad
    pts = world.scan_points_base(world.pose2d(0.0, 0.0, yaw), room=corridor, obstacles=[])
    ratio, weak = weak_direction(np.asarray(cloud(pts).normals))
    assert ratio < 0.02
    assert abs(abs(weak @ [math.cos(-yaw), math.sin(-yaw), 0.0]) - 1.0) < 0.01  # the axis
    room = world.scan_points_base(world.pose2d(0.0, 0.0, yaw))
    assert weak_direction(np.asarray(cloud(room).normals))[0] > 0.2


def test_ground_motion_rebuilds_the_climb_of_an_arc():
    """1.5 m driven while pitching onto a 15 deg ramp: the chord rises 0.195 m; a scan matcher's
    0.1 m error in z is replaced by it, x / y and the rotation are kept."""
    for pitch_deg, rise in ((-15.0, 0.195), (15.0, -0.195), (0.0, 0.0)):
        T = np.eye(4)
        for _ in range(500):
            step = np.eye(4)
            step[:3, :3] = Rotation.from_euler("y", np.radians(pitch_deg) / 500).as_matrix()
            step[0, 3] = 1.5 / 500
            T = T @ step
        assert T[2, 3] == pytest.approx(rise, abs=1e-3)
        noisy = T.copy()
        noisy[2, 3] += 0.1
        out = ground_motion(noisy)
        assert out[2, 3] == pytest.approx(T[2, 3], abs=1e-3)
        np.testing.assert_array_equal(out[:2], noisy[:2])
        np.testing.assert_array_equal(out[:3, :3], noisy[:3, :3])
    with pytest.raises(KeyframeError, match="4x4"):
        ground_motion(np.eye(3))


def test_floor_planes_under_a_level_and_a_tilted_robot():
    """A floor 0.16 m below base_link with 5 mm noise and a wall: the fit ignores the wall and
    finds the height to a few mm and the tilt to a tenth of a degree; a platform (half the floor
    0.55 m lower, as the hall floor seen from a ramp's deck) gives both levels, and a ramp
    rising ahead is not mistaken for part of the floor."""
    rng = np.random.default_rng(0)
    xy = rng.uniform(-8, 8, size=(3000, 2))
    ground = np.c_[xy, -0.16 + rng.normal(0, 0.005, len(xy))]
    wall = np.c_[np.full(500, 4.0), rng.uniform(-8, 8, 500), rng.uniform(-0.16, 3.0, 500)]
    scene = np.vstack([ground, wall])
    for pitch_deg in (0.0, 3.0):
        R = Rotation.from_euler("y", pitch_deg, degrees=True).as_matrix()
        planes = floor_planes(scene @ R.T)
        assert len(planes) == 1
        plane = planes[0]
        tilt = math.degrees(math.acos(plane[:3] @ (R @ [0, 0, 1])))
        assert tilt < 0.1
        assert plane[3] == pytest.approx(0.16, abs=0.003)
    deck = ground.copy()
    deck[deck[:, 0] > 0, 2] -= 0.55
    heights = sorted(round(float(p[3]), 3) for p in floor_planes(deck))
    assert heights == pytest.approx([0.16, 0.71], abs=0.003)
    foot = ground.copy()  # 15 deg up from x = 0, then level: a smooth blend, not a plane
    foot[:, 2] += np.clip(foot[:, 0], 0, None) * np.tan(np.radians(15)) * (foot[:, 0] < 1.0)
    foot[:, 2] += (foot[:, 0] >= 1.0) * np.tan(np.radians(15))
    assert all(p[3] == pytest.approx(0.16, abs=0.003) for p in floor_planes(foot))
    assert floor_planes(ground[:50]) == []
    with pytest.raises(KeyframeError, match="expected \\(M, 3\\)"):
        floor_planes(np.zeros((5, 2)))
