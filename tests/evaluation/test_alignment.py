"""Umeyama SE(3) / Sim(3) and origin alignment, against known transforms and evo."""

import copy

import numpy as np
import pytest
from evo.core import geometry
from evo.core.trajectory import PoseTrajectory3D
from scipy.spatial.transform import Rotation

from slamgym.evaluation.alignment import (
    Alignment,
    AlignmentError,
    align_origin,
    align_se3,
    align_sim3,
    umeyama,
)
from slamgym.evaluation.trajectory import Trajectory


def _evo(traj):
    return PoseTrajectory3D(poses_se3=list(traj.poses), timestamps=np.array(traj.stamps))


@pytest.mark.parametrize("with_scale", [False, True])
def test_recovers_a_known_transform(with_scale):
    rng = np.random.default_rng(0)
    x = rng.normal(size=(200, 3)) * [10.0, 5.0, 1.0]
    R = Rotation.from_rotvec([0.3, -1.2, 2.0]).as_matrix()
    t = np.array([4.0, -2.0, 0.5])
    c = 1.7 if with_scale else 1.0
    a = umeyama(x, c * x @ R.T + t, with_scale=with_scale)
    np.testing.assert_allclose(a.rotation, R, atol=1e-12)
    np.testing.assert_allclose(a.translation, t, atol=1e-12)
    assert a.scale == pytest.approx(c, rel=1e-12)
    np.testing.assert_allclose(a.matrix[:3, :3], c * R, atol=1e-12)


@pytest.mark.parametrize("with_scale", [False, True])
def test_equals_evo_umeyama(run3000, with_scale):
    gt, est = run3000
    ours = umeyama(est.positions, gt.positions, with_scale)
    r, t, c = geometry.umeyama_alignment(est.positions.T, gt.positions.T, with_scale)
    np.testing.assert_allclose(ours.rotation, r, atol=1e-12)
    np.testing.assert_allclose(ours.translation, t, atol=1e-9)
    assert ours.scale == pytest.approx(c, rel=1e-12)


def test_reflected_points_still_give_a_rotation():
    rng = np.random.default_rng(1)
    x = rng.normal(size=(50, 3))
    y = x * [1.0, 1.0, -1.0]  # a mirror image: the best proper rotation, never a reflection
    a = umeyama(x, y)
    assert np.linalg.det(a.rotation) == pytest.approx(1.0)
    r, _, _ = geometry.umeyama_alignment(x.T, y.T)
    np.testing.assert_allclose(a.rotation, r, atol=1e-12)


@pytest.mark.parametrize(
    ("fn", "evo_call"),
    [
        (align_se3, lambda e, r: e.align(r, correct_scale=False)),
        (align_sim3, lambda e, r: e.align(r, correct_scale=True)),
        (align_origin, lambda e, r: e.align_origin(r)),
    ],
)
def test_aligned_trajectory_equals_evo(run3000, fn, evo_call):
    gt, est = run3000
    aligned, a = fn(est, gt)
    theirs = copy.deepcopy(_evo(est))
    evo_call(theirs, _evo(gt))
    np.testing.assert_allclose(aligned.positions, theirs.positions_xyz, atol=1e-9, rtol=0)
    theirs_rot = np.array(theirs.poses_se3)[:, :3, :3]
    if fn is align_sim3:  # evo's scale() leaves rotations alone too
        theirs_rot = theirs_rot / np.cbrt(np.linalg.det(theirs_rot))[:, None, None]
    np.testing.assert_allclose(aligned.rotations, theirs_rot, atol=1e-9, rtol=0)
    assert isinstance(a, Alignment)
    assert np.array_equal(aligned.stamps, est.stamps)


def test_origin_alignment_puts_first_poses_together(run3000):
    gt, est = run3000
    aligned, _ = align_origin(est, gt)
    np.testing.assert_allclose(aligned.poses[0], gt.poses[0], atol=1e-12)


def _straight(n=100, lateral=0.0):
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, 3] = np.c_[np.arange(n) * 0.1, np.arange(n) * 0.05, lateral * np.ones(n)]
    return Trajectory(np.arange(n) * 0.1, poses)


def test_collinear_path_raises_but_origin_alignment_works():
    line = _straight()
    with pytest.raises(AlignmentError) as info:
        align_se3(line, line)
    msg = str(info.value)
    assert "rank 1" in msg and "rank >= 2" in msg and "collinear" in msg
    aligned, _ = align_origin(line, line)
    np.testing.assert_allclose(aligned.poses, line.poses, atol=1e-12)


def test_single_point_and_too_few_points_raise():
    still = Trajectory(np.arange(5.0), np.tile(np.eye(4), (5, 1, 1)))
    with pytest.raises(AlignmentError, match="rank 0"):
        align_se3(still, still)
    with pytest.raises(AlignmentError, match="2 point pair.*at least 3"):
        umeyama(np.zeros((2, 3)), np.zeros((2, 3)))


def test_mismatched_inputs_raise(run3000):
    gt, est = run3000
    with pytest.raises(AlignmentError, match="3000 poses, ground truth 10.*associate"):
        align_se3(est, gt.subset(np.arange(10)))
    with pytest.raises(AlignmentError, match="expected two"):
        umeyama(np.zeros((5, 3)), np.zeros((5, 2)))
    assert issubclass(AlignmentError, ValueError)
