"""ATE / RTE / RRE equal evo's (the oracle) to 1e-6 on drifting runs, at Δ = 10 m and 1 m."""

import json

import numpy as np
import pytest
from evo.core import filters
from evo.core import metrics as evo_metrics
from scipy.spatial.transform import Rotation

from slamgym.evaluation import metrics
from slamgym.evaluation.alignment import AlignmentError
from slamgym.evaluation.metrics import MetricsError, ate, evaluate, rotation_angle, rpe
from slamgym.evaluation.pairs import pairs_by_path
from slamgym.evaluation.sync import SyncError
from slamgym.evaluation.trajectory import Trajectory

REL = 1e-6


def _noisy_stamps(run, seed):
    """The estimate with ±4 ms stamp jitter and 3 % of its poses missing."""
    gt, est = run
    rng = np.random.default_rng(seed)
    keep = np.sort(rng.permutation(len(est))[: int(0.97 * len(est))])
    stamps = est.stamps[keep] + rng.uniform(-0.004, 0.004, len(keep))
    return gt, Trajectory(stamps, est.poses[keep])


@pytest.fixture(scope="module")
def run7000(make_run):
    return make_run(7000, seed=2)


@pytest.fixture(scope="module")
def noisy5000(make_run):
    return _noisy_stamps(make_run(5000, seed=3, t0=1.7e9), seed=3)  # epoch-sized stamps


@pytest.mark.parametrize("delta", [10.0, 1.0])
@pytest.mark.parametrize("run", ["run3000", "run7000", "noisy5000"])
def test_evaluate_equals_evo(request, evo_oracle, run, delta):
    gt, est = request.getfixturevalue(run)
    ours = evaluate(gt, est, delta_m=delta)
    theirs = evo_oracle(gt, est, delta)
    assert ours.ate_m == pytest.approx(theirs["ate_m"], rel=REL)
    assert ours.rte_pct == pytest.approx(theirs["rte_pct"], rel=REL)
    assert ours.rre_deg_per_m == pytest.approx(theirs["rre_deg_per_m"], rel=REL)
    assert ours.n_poses == theirs["n_poses"]
    assert ours.n_pairs == len(theirs["delta_ids"])
    # realistic magnitudes, not a trivial zero-error case
    assert 0.05 < ours.ate_m < 10 and 0.3 < ours.rte_pct < 20 and 0.02 < ours.rre_deg_per_m < 2


@pytest.mark.parametrize("delta", [10.0, 1.0])
def test_pairs_are_evos_pairs(run7000, evo_traj, delta):
    gt, est = run7000
    ours = rpe(gt, est, delta)
    theirs = evo_metrics.RPE(
        evo_metrics.PoseRelation.translation_part, delta, evo_metrics.Unit.meters, 0.1, True
    )
    theirs.process_data((evo_traj(gt), evo_traj(est)))
    assert ours.j.tolist() == theirs.delta_ids
    np.testing.assert_allclose(ours.translation.values, theirs.error, rtol=1e-9, atol=1e-12)


def test_evo_chooses_pairs_along_the_estimate(make_run, evo_oracle):
    """The estimate (evo's second trajectory) decides the pairs unless pairs_from_reference: an
    estimate with 20 % scale error has different pairs than its ground truth, and evo's are the
    estimate's."""
    gt, est = make_run(1500, seed=4)
    scaled = est.poses.copy()
    scaled[:, :3, 3] *= 1.2
    est = Trajectory(est.stamps, scaled)
    along_est = rpe(gt, est, 1.0, pairs_from="estimate")
    along_ref = rpe(gt, est, 1.0, pairs_from="reference")
    assert along_est.j.tolist() != along_ref.j.tolist()
    assert evo_oracle(gt, est, 1.0)["delta_ids"] == along_est.j.tolist()
    assert evo_oracle(gt, est, 1.0, pairs_from_reference=True)["delta_ids"] == along_ref.j.tolist()


@pytest.mark.parametrize("delta", [10.0, 1.0])
def test_pairs_from_reference_equals_evo(run3000, evo_oracle, delta):
    gt, est = run3000
    ours = evaluate(gt, est, delta_m=delta, pairs_from="reference")
    theirs = evo_oracle(gt, est, delta, pairs_from_reference=True)
    assert ours.rte_pct == pytest.approx(theirs["rte_pct"], rel=REL)
    assert ours.rre_deg_per_m == pytest.approx(theirs["rre_deg_per_m"], rel=REL)
    assert ours.pairs_from == "reference"


def _poses_along_x(steps):
    poses = np.tile(np.eye(4), (len(steps) + 1, 1, 1))
    poses[1:, 0, 3] = np.cumsum(steps)
    return list(poses)


@pytest.mark.parametrize("seed", range(20))
def test_pair_search_equals_evo_filter_on_ties(seed):
    """Steps on a binary grid (exact sums), many zero steps (stops): residuals tie exactly,
    distances repeat; the first minimiser must still be evo's."""
    rng = np.random.default_rng(seed)
    steps = rng.choice([0.0, 0.0, 0.125, 0.25, 0.5, 0.375], size=300)
    poses = _poses_along_x(steps)
    for delta, tol in ((1.0, 0.1), (1.0, 0.0), (2.0, 0.25), (0.3, 0.03), (5.0, 0.5)):
        theirs = filters.filter_pairs_by_path(poses, delta, tol, all_pairs=True)
        d = np.concatenate([[0.0], np.cumsum(steps)])
        i, j = pairs_by_path(d, delta, tol)
        assert list(zip(i.tolist(), j.tolist())) == theirs, (delta, tol)


def test_pair_search_equals_evo_filter_on_random_paths():
    rng = np.random.default_rng(5)
    for _ in range(10):
        steps = rng.exponential(0.1, 400) * (rng.random(400) > 0.2)
        poses = _poses_along_x(steps)
        for delta in (0.5, 1.0, 3.0):
            theirs = filters.filter_pairs_by_path(poses, delta, 0.1 * delta, all_pairs=True)
            i, j = pairs_by_path(np.concatenate([[0.0], np.cumsum(steps)]), delta, 0.1 * delta)
            assert list(zip(i.tolist(), j.tolist())) == theirs


def test_rotation_angle_is_accurate_everywhere():
    rng = np.random.default_rng(6)
    axes = rng.normal(size=(2000, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([10.0 ** rng.uniform(-10, 0, 1000), rng.uniform(0, np.pi, 999), [0]])
    R = Rotation.from_rotvec(axes * angles[:, None]).as_matrix()
    np.testing.assert_allclose(rotation_angle(R), angles, rtol=1e-9, atol=1e-15)


def test_ate_and_rpe_series_equal_evo_statistics(run3000, evo_traj):
    gt, est = run3000
    _evo = evo_traj
    errors = ate(gt, est)
    theirs = evo_metrics.APE(evo_metrics.PoseRelation.translation_part)
    aligned = _evo(est)
    aligned.align(_evo(gt))
    theirs.process_data((_evo(gt), aligned))
    ours_stats, evo_stats = errors.stats(), theirs.get_all_statistics()
    for key, value in ours_stats.items():
        assert value == pytest.approx(evo_stats[key], rel=REL), key
    rel = rpe(gt, est, 10.0)
    assert rel.rte_pct == pytest.approx(rel.translation.mean * 10.0)
    assert rel.rre_deg_per_m == pytest.approx(rel.rotation_deg.mean / 10.0)


def test_other_alignments(run3000):
    gt, est = run3000
    se3, sim3, origin, none = (ate(gt, est, a).rmse for a in ("se3", "sim3", "origin", "none"))
    assert sim3 <= se3 + 1e-12 < origin and se3 < none
    with pytest.raises(MetricsError, match="alignment = 'affine'"):
        ate(gt, est, "affine")


def test_perfect_estimate_in_another_frame_scores_zero(run3000):
    gt, _ = run3000
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec([0.0, 0.0, 1.0]).as_matrix()
    T[:3, 3] = [5.0, -3.0, 1.0]
    r = evaluate(gt, gt.transformed(T), delta_m=1.0)
    assert r.ate_m < 1e-9 and r.rte_pct < 1e-9 and r.rre_deg_per_m < 1e-9
    assert r.coverage == 1.0 and r.n_poses == len(gt)
    assert r.distance_m == pytest.approx(gt.path_length)


def test_result_fields_and_json(noisy5000):
    r = evaluate(*noisy5000)
    d = r.as_dict()
    for key in ("ate_m", "rte_pct", "rre_deg_per_m", "coverage", "distance_m", "n_poses"):
        assert key in d
    assert r.coverage == pytest.approx(0.97, abs=1e-3)
    json.dumps(d)
    assert any("coverage" in line for line in r.lines())


def test_delta_longer_than_the_path(run3000):
    gt, est = run3000
    with pytest.raises(MetricsError, match=r"delta_m = 500 m is longer than the estimate's path"):
        evaluate(gt, est, delta_m=500.0)


def test_delta_between_poses_has_no_pairs():
    steps = np.full(50, 1.0)  # poses 1 m apart: nothing within ±0.05 m of 0.5 m
    poses = np.array(_poses_along_x(steps))
    poses[:, 1, 3] = np.sin(np.arange(51))  # not collinear
    traj = Trajectory(np.arange(51.0), poses)
    with pytest.raises(MetricsError, match="not matched within"):
        rpe(traj, traj, 0.5)


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"delta_m": 0.0}, "delta_m = 0.0"),
        ({"delta_m": float("nan")}, "delta_m = nan"),
        ({"pairs_from": "ground truth"}, "pairs_from"),
        ({"rel_delta_tol": -0.1}, "rel_delta_tol"),
    ],
)
def test_bad_parameters(run3000, kwargs, word):
    with pytest.raises(MetricsError, match=word):
        evaluate(*run3000, **kwargs)


def test_typed_errors_from_every_stage(run3000):
    gt, est = run3000
    with pytest.raises(SyncError, match="coverage"):
        evaluate(gt, est.subset(np.arange(1000)))
    line = np.tile(np.eye(4), (200, 1, 1))
    line[:, 0, 3] = np.arange(200) * 0.1
    straight = Trajectory(np.arange(200) * 0.1, line)
    with pytest.raises(AlignmentError, match="collinear"):
        evaluate(straight, straight, delta_m=1.0)
    with pytest.raises(MetricsError, match="3000 poses, estimate 10"):
        rpe(gt, est.subset(np.arange(10)), 1.0)
    for cls in (MetricsError, SyncError, AlignmentError):
        assert issubclass(cls, ValueError)
    assert metrics.REL_DELTA_TOL == 0.1
