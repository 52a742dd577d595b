"""Association: evo's matches, exactly, plus coverage and a typed error when it is too low."""

import numpy as np
import pytest
from evo.core import sync as evo_sync
from evo.core.trajectory import PoseTrajectory3D

from slamgym.evaluation.sync import (
    MAX_TIME_DIFF,
    SyncError,
    associate,
    expected_matches,
    matching_indices,
)
from slamgym.evaluation.trajectory import Trajectory


def _assert_same_as_evo(gt, est, assoc):
    ref, e = evo_sync.associate_trajectories(
        PoseTrajectory3D(poses_se3=list(gt.poses), timestamps=np.array(gt.stamps)),
        PoseTrajectory3D(poses_se3=list(est.poses), timestamps=np.array(est.stamps)),
        max_diff=MAX_TIME_DIFF,
    )
    assert assoc.n_matched == ref.num_poses
    assert np.array_equal(assoc.gt.poses, np.array(ref.poses_se3))
    assert np.array_equal(assoc.est.poses, np.array(e.poses_se3))


def _jittered(run, rng, keep=1.0, jitter=0.004):
    gt, est = run
    idx = np.sort(rng.permutation(len(est))[: int(keep * len(est))])
    stamps = est.stamps[idx] + rng.uniform(-jitter, jitter, len(idx))
    return Trajectory(stamps, est.poses[idx])


def test_identical_stamps_match_one_to_one(run3000):
    gt, est = run3000
    assoc = associate(gt, est)
    assert assoc.coverage == 1.0 and assoc.n_expected == len(gt)
    assert np.array_equal(assoc.gt_indices, np.arange(len(gt)))
    assert np.array_equal(assoc.est_indices, np.arange(len(gt)))
    _assert_same_as_evo(gt, est, assoc)


@pytest.mark.parametrize("keep", [1.0, 0.97])
def test_noisy_stamps_match_like_evo(run3000, keep):
    rng = np.random.default_rng(3)
    est = _jittered(run3000, rng, keep=keep)
    gt = run3000[0]
    assoc = associate(gt, est)
    assert assoc.coverage == pytest.approx(len(est) / len(gt), abs=1e-3)
    _assert_same_as_evo(gt, est, assoc)
    assert np.all(np.abs(gt.stamps[assoc.gt_indices] - est.stamps[assoc.est_indices]) <= 0.01)


def test_ground_truth_shorter_than_estimate(run3000):
    # evo starts from the trajectory with fewer poses; here the ground truth
    rng = np.random.default_rng(4)
    gt_full, est = run3000
    keep = np.sort(rng.permutation(len(gt_full))[:2500])
    gt = gt_full.subset(keep)
    assoc = associate(gt, est)
    assert assoc.n_matched == 2500 and assoc.coverage == 1.0
    _assert_same_as_evo(gt, est, assoc)


def test_dense_ground_truth_sparse_estimate():
    # ground truth at 100 Hz, estimate at 10 Hz with jitter: coverage counts estimate periods
    rng = np.random.default_rng(5)
    t_gt = np.arange(20000) * 0.01
    gt = Trajectory(t_gt, _line(len(t_gt)))
    t_est = np.arange(2000) * 0.1 + rng.uniform(-0.003, 0.003, 2000)
    t_est[0] = 0.0
    est = Trajectory(t_est, _line(2000))
    assoc = associate(gt, est)
    assert assoc.n_matched == 2000
    assert expected_matches(gt, est) == 2000 and assoc.coverage == 1.0
    _assert_same_as_evo(gt, est, assoc)


def test_matching_indices_equal_evo_on_ties_and_edges():
    # stamps on a binary grid make exact ties (half-way stamps, differences == max_diff)
    rng = np.random.default_rng(6)
    for _ in range(50):
        long = np.unique(rng.integers(0, 400, 150)) / 256.0
        short = np.unique(rng.integers(-20, 420, 100)) / 256.0
        max_diff = 2 / 256.0
        ours = matching_indices(short, long, max_diff)
        theirs = evo_sync.matching_time_indices(short, long, max_diff)
        assert ours[0].tolist() == theirs[0] and ours[1].tolist() == theirs[1]


def test_duplicate_matches_keep_stamps_increasing():
    # two estimate stamps nearest the same ground-truth pose: evo duplicates that pose
    gt = Trajectory([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7], _line(8))
    est = Trajectory([0.095, 0.104, 0.3, 0.5, 0.7], _line(5))
    assoc = associate(gt, est, min_coverage=0.0)
    assert assoc.gt_indices.tolist() == [1, 1, 3, 5, 7]
    assert np.all(np.diff(assoc.gt.stamps) > 0) and np.array_equal(assoc.gt.stamps, est.stamps)
    _assert_same_as_evo(gt, est, assoc)


def test_coverage_below_threshold_raises(run3000):
    gt, est = run3000
    half = est.subset(np.arange(len(est) // 2))  # the front-end stopped half-way
    with pytest.raises(SyncError) as info:
        associate(gt, half)
    msg = str(info.value)
    assert "coverage 0.500" in msg and "1500 of 3000" in msg and "min_coverage = 0.9" in msg
    assoc = associate(gt, half, min_coverage=0.4)
    assert assoc.coverage == pytest.approx(0.5)
    rng = np.random.default_rng(7)
    holes = _jittered(run3000, rng, keep=0.7)
    with pytest.raises(SyncError, match="coverage 0.70"):
        associate(gt, holes)


def test_no_common_clock_raises(run3000):
    gt, est = run3000
    shifted = Trajectory(est.stamps + 1e4, est.poses)
    with pytest.raises(SyncError, match="0 pose.* matched within 0.01 s.*one clock"):
        associate(gt, shifted)


@pytest.mark.parametrize(
    ("kwargs", "word"), [({"max_diff": -1.0}, "max_diff"), ({"min_coverage": 1.5}, "min_coverage")]
)
def test_bad_parameters(run3000, kwargs, word):
    with pytest.raises(SyncError, match=word):
        associate(*run3000, **kwargs)


def test_error_is_value_error():
    assert issubclass(SyncError, ValueError)


def _line(n):
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, 0, 3] = np.arange(n) * 0.1
    return poses
