"""The collision test's compiled loops and the free joint's pose matrices, against plain code."""

import math

import mujoco
import numpy as np

from slamgym.envs.collision import anyone_within, pushing
from slamgym.envs.sim import pose_from_qpos_into, pose_matrix
from slamgym.transforms import pose_from_qpos


def test_pose_matrix_is_the_numpy_construction():
    rng = np.random.default_rng(2)
    mat = np.empty(9)
    for _ in range(50):
        qpos = rng.normal(size=12)
        adr = int(rng.integers(0, 5))
        mujoco.mju_quat2Mat(mat, qpos[adr + 3 : adr + 7] / np.linalg.norm(qpos[adr + 3 : adr + 7]))
        expected = np.eye(4)
        expected[:3, :3] = mat.reshape(3, 3)
        expected[:3, 3] = qpos[adr : adr + 3]
        got = pose_matrix(mat, qpos, adr)
        np.testing.assert_array_equal(got, expected)
        assert got is not pose_matrix(mat, qpos, adr)  # a new array each call (info keeps it)


def test_pose_from_qpos_into_is_pose_from_qpos_bit_for_bit():
    rng = np.random.default_rng(4)
    out = np.full((4, 4), np.nan)
    for _ in range(200):
        qpos = rng.normal(size=12)  # quaternions as they come, not normalised
        adr = int(rng.integers(0, 5))
        pose_from_qpos_into(qpos, adr, out)
        np.testing.assert_array_equal(out, pose_from_qpos(qpos[adr : adr + 7]))


def test_pushing_finds_the_first_push_and_skips_support():
    is_robot = np.array([False, True, True, False, False])
    is_static = np.array([True, False, False, True, False])  # geom 4: neither (a person)
    up, side = [0, 0, 1.0, 1, 0, 0, 0, 1, 0], [1.0, 0, 0, 0, 1, 0, 0, 0, 1]
    support_z = math.cos(math.radians(45.0))
    cases = [
        ([[0, 1], [3, 2]], [up, up], -1),  # the floor under two robot geoms: support
        ([[0, 1], [2, 3]], [up, side], 3),  # a push by a robot geom, either order
        ([[3, 1], [0, 2]], [side, side], 3),  # the first push is named
        ([[1, 4], [4, 3]], [side, side], -1),  # robot with a person, person with the wall
        ([[1, 2]], [side], -1),  # robot with itself
    ]
    for geom, frame, expected in cases:
        got = pushing(np.array(geom, np.int32), np.array(frame), is_robot, is_static, support_z)
        assert got == expected, (geom, frame)
    tilt = [math.sin(0.8), 0, math.cos(0.8), 0, 1, 0, 0, 0, 1]  # 46° from vertical: a push
    assert (
        pushing(np.array([[1, 0]], np.int32), np.array([tilt]), is_robot, is_static, support_z) == 0
    )


def test_anyone_within_reads_only_the_given_rows():
    pos = np.array([[0.0, 0.0, 0], [5.0, 0.0, 0], [1.0, 1.0, 0]])
    assert anyone_within(pos, np.array([1]), 0.0, 0.0, 25.0)  # exactly at the reach: within
    assert not anyone_within(pos, np.array([1]), 0.0, 0.0, np.nextafter(25.0, 0))
    assert not anyone_within(pos, np.array([1, 2]), 10.0, 10.0, 1.0)
    assert anyone_within(pos, np.array([1, 2]), 1.5, 1.0, 0.5)
