"""Property tests of ATE / RTE / RRE: identities and invariances that must hold on any drive, and
typed errors (ValueError subclasses) for every input the metrics cannot score."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from property_strategies import rigid_transforms, trajectories
from scipy.spatial.transform import Rotation

from slamgym.evaluation.alignment import AlignmentError
from slamgym.evaluation.metrics import MetricsError, ate, evaluate, rotation_angle, rpe
from slamgym.evaluation.pairs import pairs_by_path
from slamgym.trajectory import Trajectory


def _spread(traj: Trajectory) -> float:
    """Second singular value / first of the centred positions: ~0 for a straight line, where
    the alignment is not unique (and raises)."""
    p = traj.positions - traj.positions.mean(axis=0)
    s = np.linalg.svd(p, compute_uv=False)
    return float(s[1] / s[0]) if s[0] > 0 else 0.0


def _noisy(traj: Trajectory, noise: np.ndarray, rotnoise: np.ndarray) -> Trajectory:
    poses = np.array(traj.poses)
    poses[:, :3, 3] += noise
    poses[:, :3, :3] = Rotation.from_rotvec(rotnoise).as_matrix() @ poses[:, :3, :3]
    return Trajectory(traj.stamps, poses)


@st.composite
def pairs(draw, min_poses: int = 6):
    """(ground truth, estimate): a drive and a perturbed copy (cm-dm noise), well spread."""
    gt = draw(trajectories(min_poses=min_poses))
    n = len(gt)
    noise = draw(hnp.arrays(np.float64, (n, 3), elements=st.floats(-0.3, 0.3)))
    rotnoise = draw(hnp.arrays(np.float64, (n, 3), elements=st.floats(-0.05, 0.05)))
    assume(_spread(gt) > 0.05)
    return gt, _noisy(gt, noise, rotnoise)


def _delta(gt: Trajectory) -> float:
    return max(gt.path_length / 4.0, 1e-3)


def _pairable(traj: Trajectory, delta: float, rel_tol: float) -> bool:
    """Whether some pose pair lies ``delta`` (± rel_tol x delta) along ``traj``: a drive with
    one step longer than its other steps together may have none, and rpe then raises."""
    i, _ = pairs_by_path(traj.distances, delta, rel_tol * delta)
    return i.size > 0


def _tied(traj: Trajectory, delta: float, tol: float) -> bool:
    """Whether some pose's pair along ``traj`` is a tie: two later poses equally near Δ, or the
    nearest one at the tolerance's edge. Only drives of equal steps (which the generator
    shrinks to) make them, and a rounding of the path's length breaks them either way."""
    d = traj.distances
    eps = 1e-8 * (1.0 + float(np.abs(traj.positions).max()))
    for i in range(len(d) - 1):
        res = np.sort(np.abs(d[i + 1 :] - d[i] - delta))
        if abs(res[0] - tol) < eps or (len(res) > 1 and res[1] - res[0] < eps):
            return True
    return False


@settings(max_examples=30)
@given(trajectories(min_poses=4))
def test_a_trajectory_scores_zero_against_itself(gt):
    assume(_spread(gt) > 1e-3)
    extent = 1.0 + float(np.abs(gt.positions).max())
    assert ate(gt, gt).rmse <= 1e-9 * extent
    rel = rpe(gt, gt, _delta(gt), rel_delta_tol=1.0)
    assert rel.translation.max <= 1e-9 * extent
    assert rel.rotation_deg.max <= 1e-6
    result = evaluate(gt, gt, delta_m=_delta(gt), rel_delta_tol=1.0)
    assert result.coverage == 1.0 and result.n_poses == len(gt)
    assert result.ate_m <= 1e-9 * extent and result.rte_pct <= 1e-6


@settings(max_examples=30)
@given(pairs(), rigid_transforms())
def test_ate_is_invariant_under_a_rigid_motion_of_the_estimate(pair, T):
    gt, est = pair
    a = ate(gt, est).rmse
    b = ate(gt, est.transformed(T)).rmse
    assert b == pytest.approx(a, rel=1e-6, abs=1e-7)


@settings(max_examples=30)
@given(pairs(), rigid_transforms(), st.floats(0.01, 100.0))
def test_sim3_ate_is_invariant_under_a_similarity_of_the_estimate(pair, T, scale):
    gt, est = pair
    S = np.array(T)
    poses = np.array(est.poses)
    poses[:, :3, 3] *= scale
    moved = Trajectory(est.stamps, S @ poses)
    a = ate(gt, est, "sim3").rmse
    assert ate(gt, moved, "sim3").rmse == pytest.approx(a, rel=1e-6, abs=1e-7)


@settings(max_examples=30)
@given(pairs())
def test_alignment_never_increases_the_error(pair):
    """Umeyama minimises the RMSE: over SE(3) below no alignment and origin alignment (one of
    the rigid motions it minimises over), over Sim(3) below SE(3)."""
    gt, est = pair
    se3 = ate(gt, est, "se3").rmse
    tol = 1e-9 * (1.0 + float(np.abs(gt.positions).max()))
    assert se3 <= ate(gt, est, "none").rmse + tol
    assert se3 <= ate(gt, est, "origin").rmse + tol
    assert ate(gt, est, "sim3").rmse <= se3 + tol


@settings(max_examples=30)
@given(pairs(), rigid_transforms(), rigid_transforms())
def test_rpe_is_invariant_under_rigid_motions_of_either_frame(pair, T, U):
    """Relative errors need no alignment: moving either world frame changes nothing (pairs are
    taken along the reference, which the motion of the estimate leaves as it was; along the
    estimate, whose moved copy's path may round differently, unless a pair is a tie)."""
    gt, est = pair
    delta = _delta(gt)
    assume(_pairable(gt, delta, 0.5) and _pairable(est, delta, 0.5))
    assume(not _tied(est, delta, 0.5 * delta))
    a = rpe(gt, est, delta, pairs_from="reference", rel_delta_tol=0.5)
    b = rpe(gt, est.transformed(T), delta, pairs_from="reference", rel_delta_tol=0.5)
    assert np.array_equal(a.i, b.i) and np.array_equal(a.j, b.j)
    np.testing.assert_allclose(b.translation.values, a.translation.values, rtol=0, atol=1e-7)
    np.testing.assert_allclose(b.rotation_deg.values, a.rotation_deg.values, rtol=0, atol=1e-5)
    c = rpe(gt.transformed(U), est.transformed(T), delta, rel_delta_tol=0.5)
    d = rpe(gt, est, delta, rel_delta_tol=0.5)
    assert np.array_equal(c.i, d.i) and np.array_equal(c.j, d.j)
    np.testing.assert_allclose(c.translation.values, d.translation.values, rtol=0, atol=1e-7)


@settings(max_examples=30)
@given(pairs(), st.integers(-8, 8))
def test_rte_and_rre_scale_with_the_world(pair, k):
    """Scaling the world (both trajectories and Δ) by 2^k (exact in floating point) keeps the
    pairs and RTE %, scales the translation errors by 2^k and RRE (deg/m) by 2^-k."""
    gt, est = pair
    s = 2.0**k

    def scaled(t: Trajectory) -> Trajectory:
        poses = np.array(t.poses)
        poses[:, :3, 3] *= s
        return Trajectory(t.stamps, poses)

    delta = _delta(gt)
    assume(_pairable(est, delta, 0.5))
    a = rpe(gt, est, delta, rel_delta_tol=0.5)
    b = rpe(scaled(gt), scaled(est), delta * s, rel_delta_tol=0.5)
    assert np.array_equal(a.i, b.i) and np.array_equal(a.j, b.j)
    np.testing.assert_allclose(b.translation.values, s * a.translation.values, rtol=1e-12)
    assert b.rte_pct == pytest.approx(a.rte_pct, rel=1e-12)
    assert b.rre_deg_per_m == pytest.approx(a.rre_deg_per_m / s, rel=1e-12)
    assert ate(scaled(gt), scaled(est)).rmse == pytest.approx(s * ate(gt, est).rmse, rel=1e-6)


@settings(max_examples=30)
@given(trajectories(min_poses=4), st.floats(-0.5, 0.5))
def test_a_scale_drift_gives_its_rte_exactly(gt, eps):
    """An estimate whose every motion is (1 + eps) times too long, turning right: each pair's
    translation error is |eps| times the pair's true chord, rotation error 0."""
    poses = np.array(gt.poses)
    poses[:, :3, 3] *= 1.0 + eps
    est = Trajectory(gt.stamps, poses)
    rel = rpe(gt, est, _delta(gt), pairs_from="reference", rel_delta_tol=1.0)
    chords = np.linalg.norm(gt.positions[rel.j] - gt.positions[rel.i], axis=1)
    np.testing.assert_allclose(rel.translation.values, abs(eps) * chords, rtol=1e-9, atol=1e-9)
    assert rel.rotation_deg.max <= 1e-6


@settings(max_examples=60)
@given(
    hnp.arrays(np.float64, (5, 3), elements=st.floats(-1.0, 1.0)),
    hnp.arrays(np.float64, 5, elements=st.floats(0.0, np.pi - 1e-6)),
)
def test_rotation_angle_is_the_rotation_vector_norm(axes, angles):
    """Angles from 0 to just below pi about any axis (a zero axis drawn stands for x)."""
    norms = np.linalg.norm(axes, axis=1, keepdims=True)
    axes = np.where(norms > 1e-6, axes / np.maximum(norms, 1e-300), [1.0, 0.0, 0.0])
    rotvecs = axes * angles[:, None]
    R = Rotation.from_rotvec(rotvecs).as_matrix()
    np.testing.assert_allclose(rotation_angle(R), np.linalg.norm(rotvecs, axis=1), atol=1e-9)


@settings(max_examples=30)
@given(pairs(), st.floats(1e-6, 0.99))
def test_metrics_are_finite_and_non_negative(pair, tol):
    gt, est = pair
    assume(_pairable(est, _delta(gt), 1.0))
    result = evaluate(gt, est, delta_m=_delta(gt), rel_delta_tol=1.0)
    for v in (result.ate_m, result.rte_pct, result.rre_deg_per_m, result.ate_max_m):
        assert np.isfinite(v) and v >= 0
    rel = rpe(gt, est, _delta(gt), rel_delta_tol=1.0)
    assert (rel.rotation_deg.values <= 180.0).all()


# ----------------------------------------------------------------- what the metrics refuse

BAD_NUMBERS = st.one_of(
    st.sampled_from([0.0, -1.0, float("nan"), float("inf"), -float("inf"), None, "10", [10.0]]),
    st.sampled_from([True, {}, np.array([1.0, 2.0])]),
    st.floats(max_value=0.0),
)


@settings(max_examples=30)
@given(pairs(), BAD_NUMBERS)
def test_bad_delta_is_a_metrics_error(pair, delta):
    gt, est = pair
    with pytest.raises(MetricsError, match="delta_m"):
        rpe(gt, est, delta)
    with pytest.raises(MetricsError, match="delta_m"):
        evaluate(gt, est, delta_m=delta)


@settings(max_examples=30)
@given(pairs(), st.one_of(st.text(max_size=6), st.none(), st.just(["se3"]), st.integers()))
def test_bad_alignment_or_pairs_from_is_a_metrics_error(pair, name):
    gt, est = pair
    assume(name not in ("se3", "sim3", "origin", "none", "estimate", "reference"))
    with pytest.raises(MetricsError, match="alignment"):
        ate(gt, est, name)
    with pytest.raises(MetricsError, match="pairs_from"):
        rpe(gt, est, 1.0, pairs_from=name)


@settings(max_examples=30)
@given(pairs(), st.integers(1, 5))
def test_unequal_lengths_are_a_metrics_error(pair, cut):
    gt, est = pair
    assume(len(est) - cut >= 2)
    short = est.subset(np.arange(len(est) - cut))
    with pytest.raises(MetricsError, match="poses"):
        ate(gt, short)
    with pytest.raises(MetricsError, match="poses"):
        rpe(gt, short, 1.0)


@settings(max_examples=30)
@given(
    trajectories(min_poses=3, max_poses=12), hnp.arrays(np.float64, 3, elements=st.floats(-1, 1))
)
def test_a_straight_line_cannot_be_aligned(traj, direction):
    """Collinear positions leave a rotation about the line free: an AlignmentError, not a
    silently arbitrary ATE."""
    assume(np.linalg.norm(direction) > 0.1)
    poses = np.array(traj.poses)
    poses[:, :3, 3] = np.arange(len(traj))[:, None] * direction
    line = Trajectory(traj.stamps, poses)
    with pytest.raises(AlignmentError, match="collinear"):
        ate(line, line)


@settings(max_examples=30)
@given(pairs(), st.floats(1e13, 1e300))
def test_huge_coordinates_are_a_metrics_error_not_an_overflow(pair, offset):
    gt, est = pair
    shift = np.eye(4)
    shift[:3, 3] = offset
    far = est.transformed(shift)
    with pytest.raises(MetricsError, match="coordinate"):
        ate(gt, far)
    with pytest.raises(MetricsError, match="coordinate"):
        rpe(far, far, 1.0)
