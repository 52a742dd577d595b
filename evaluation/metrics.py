"""ATE, RTE and RRE as the seed's toolkit computes them with evo (numbers equal evo's).

* ATE (seed eq. 3.3): RMSE of ``||p_est_aligned - p_gt||`` after SE(3) Umeyama alignment of
  the estimate to the ground truth (evo ``APE(translation_part)`` after
  ``align(correct_scale=False)``).
* RPE (seed eq. 3.4, 3.5; evo ``RPE(delta_unit=meters, all_pairs=True, rel_delta_tol=0.1)``,
  no alignment): for pose pairs ``(i, j)`` Δ metres apart along the estimate's path (evo's
  default; the reference's as an option), ``E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)`` with ``Q`` the
  ground truth and ``P`` the estimate (TUM RGB-D notation, evo's ``rpe_base``).
  RTE = mean ``||trans(E_ij)||`` / Δ x 100 %, RRE = mean ``angle(rot(E_ij))`` in degrees / Δ.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from slamgym.evaluation import alignment as al
from slamgym.evaluation.pairs import pairs_by_path
from slamgym.evaluation.result import Errors, EvaluationResult, RelativeErrors
from slamgym.evaluation.sync import MAX_TIME_DIFF, MIN_COVERAGE, associate
from slamgym.trajectory import Trajectory

REL_DELTA_TOL = 0.1  # pairs within ±0.1 Δ of Δ (evo's default, the toolkit's setting)
PAIRS_FROM = ("estimate", "reference")
#: coordinates beyond this (m) are refused: path lengths and the alignment's sums of squares
#: would lose all precision or overflow long before float64's 1.8e308 (ECEF, UTM: ~1e7 m)
MAX_COORDINATE_M = 1e12
ALIGNMENTS = {"se3": al.align_se3, "sim3": al.align_sim3, "origin": al.align_origin}


class MetricsError(ValueError):
    """Metric parameters or trajectories a metric cannot be computed on."""


def ate(gt: Trajectory, est: Trajectory, alignment: str = "se3") -> Errors:
    """Per-pose position error after aligning ``est`` to ``gt`` ("se3", "sim3", "origin" or
    "none"); ``.rmse`` is the ATE. The trajectories must be associated (same length)."""
    _check_pair(gt, est)
    if not (isinstance(alignment, str) and alignment in (*ALIGNMENTS, "none")):
        raise MetricsError(f"alignment = {alignment!r}; expected one of {[*ALIGNMENTS, 'none']}")
    if alignment != "none":
        est, _ = ALIGNMENTS[alignment](est, gt)
    return Errors(np.linalg.norm(est.positions - gt.positions, axis=1))


def rpe(
    gt: Trajectory,
    est: Trajectory,
    delta_m: float,
    rel_delta_tol: float = REL_DELTA_TOL,
    pairs_from: str = "estimate",
) -> RelativeErrors:
    """Relative pose errors over all pairs ``delta_m`` (± ``rel_delta_tol`` x Δ) metres apart
    along the ``pairs_from`` trajectory's path; no alignment (it cancels in ``Q_i^-1 Q_j``)."""
    _check_pair(gt, est)
    _check_rpe_args(delta_m, rel_delta_tol, pairs_from)
    along = est if pairs_from == "estimate" else gt
    distances = along.distances
    tol = delta_m * rel_delta_tol  # the same product evo forms
    i, j = pairs_by_path(distances, delta_m, tol)
    if i.size == 0:
        path = float(distances[-1])
        why = (
            f"longer than the {pairs_from}'s path ({path:.3f} m)"
            if path + tol < delta_m
            else f"not matched within ±{tol:g} m by any pose pair on the {pairs_from}'s "
            f"{path:.3f} m path (poses too far apart)"
        )
        raise MetricsError(f"delta_m = {delta_m:g} m is {why}; expected a shorter Δ")
    Rq, tq = _relative(gt, i, j)
    Rp, tp = _relative(est, i, j)
    # E = Q_rel^-1 P_rel: R_E = R_q^T R_p, t_E = R_q^T (t_p - t_q)
    RqT = Rq.transpose(0, 2, 1)
    Re = RqT @ Rp
    te = (RqT @ (tp - tq)[:, :, None])[:, :, 0]
    return RelativeErrors(
        i=i,
        j=j,
        translation=Errors(np.linalg.norm(te, axis=1)),
        rotation_deg=Errors(np.rad2deg(rotation_angle(Re))),
        delta_m=float(delta_m),
        pairs_from=pairs_from,
    )


def rotation_angle(R: np.ndarray) -> np.ndarray:
    """Angle (rad, in [0, pi]) of rotations (..., 3, 3): ``atan2(||vee(R - R^T)|| / 2,
    (tr R - 1) / 2)``, i.e. the trace's ``cos`` paired with the skew part's ``sin``, which
    stays accurate near 0 where ``arccos`` of the trace alone loses half the digits."""
    cos = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    skew = np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    return np.arctan2(np.linalg.norm(skew, axis=-1) / 2.0, cos)


def evaluate(
    gt: Trajectory,
    est: Trajectory,
    delta_m: float = 10.0,
    max_time_diff: float = MAX_TIME_DIFF,
    min_coverage: float = MIN_COVERAGE,
    pairs_from: str = "estimate",
    rel_delta_tol: float = REL_DELTA_TOL,
) -> EvaluationResult:
    """Associate ``est`` with ``gt`` by time, then ATE, RTE and RRE over Δ = ``delta_m``."""
    _check_rpe_args(delta_m, rel_delta_tol, pairs_from)  # before the work, not after
    assoc = associate(gt, est, max_diff=max_time_diff, min_coverage=min_coverage)
    g, e = assoc.gt, assoc.est
    abs_err = ate(g, e, "se3")
    rel = rpe(g, e, delta_m, rel_delta_tol=rel_delta_tol, pairs_from=pairs_from)
    return EvaluationResult(
        ate_m=abs_err.rmse,
        rte_pct=rel.rte_pct,
        rre_deg_per_m=rel.rre_deg_per_m,
        coverage=assoc.coverage,
        distance_m=g.path_length,
        n_poses=assoc.n_matched,
        delta_m=float(delta_m),
        n_pairs=len(rel.i),
        ate_max_m=abs_err.max,
        rte_m=rel.translation.mean,
        rre_deg=rel.rotation_deg.mean,
        n_expected=assoc.n_expected,
        duration_s=g.duration,
        pairs_from=pairs_from,
        max_time_diff_s=float(max_time_diff),
    )


def _relative(traj: Trajectory, i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``T_i^-1 T_j`` for all pairs: rotation ``R_i^T R_j``, translation ``R_i^T (t_j - t_i)``."""
    R, t = traj.rotations, traj.positions
    RiT = R[i].transpose(0, 2, 1)
    return RiT @ R[j], (RiT @ (t[j] - t[i])[:, :, None])[:, :, 0]


def is_real(value) -> bool:
    """A real number (Python or numpy; not a bool, a string or an array)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def _check_rpe_args(delta_m: float, rel_delta_tol: float, pairs_from: str) -> None:
    if not (is_real(delta_m) and math.isfinite(delta_m) and delta_m > 0):
        raise MetricsError(f"delta_m = {delta_m!r}; expected a path distance > 0 in metres")
    if not (is_real(rel_delta_tol) and rel_delta_tol >= 0):
        raise MetricsError(f"rel_delta_tol = {rel_delta_tol!r}; expected a fraction >= 0")
    if not (isinstance(pairs_from, str) and pairs_from in PAIRS_FROM):
        raise MetricsError(f"pairs_from = {pairs_from!r}; expected one of {PAIRS_FROM}")


def _check_pair(gt: Trajectory, est: Trajectory) -> None:
    if len(gt) != len(est):
        raise MetricsError(
            f"ground truth has {len(gt)} poses, estimate {len(est)}; expected associated "
            "trajectories of equal length (sync.associate)"
        )
    for name, traj in (("ground truth", gt), ("estimate", est)):
        extent = float(np.abs(traj.positions).max())
        if not extent <= MAX_COORDINATE_M:
            raise MetricsError(
                f"{name} has a coordinate of {extent:g} m; expected |x|, |y|, |z| <= "
                f"{MAX_COORDINATE_M:g} m (beyond that squared distances overflow)"
            )
