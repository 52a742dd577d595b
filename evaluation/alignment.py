"""Aligning an estimate to the ground truth: Umeyama SE(3) / Sim(3), or the first pose.

Umeyama, S. "Least-squares estimation of transformation parameters between two point patterns",
IEEE PAMI 13(4), 1991; equation numbers below are the paper's, as in evo's
``geometry.umeyama_alignment`` (which this mirrors, vectorised).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slamgym.trajectory import Trajectory


class AlignmentError(ValueError):
    """Point sets that do not determine an alignment (too few, collinear, mismatched)."""


@dataclass(frozen=True)
class Alignment:
    """``y ~ scale * rotation @ x + translation``."""

    rotation: np.ndarray  # (3, 3)
    translation: np.ndarray  # (3,)
    scale: float = 1.0

    @property
    def matrix(self) -> np.ndarray:
        """The 4x4 Sim(3) matrix ``[[s R, t], [0, 1]]``."""
        T = np.eye(4)
        T[:3, :3] = self.scale * self.rotation
        T[:3, 3] = self.translation
        return T

    def apply(self, traj: Trajectory) -> Trajectory:
        """``traj`` moved into the reference frame: positions scaled, rotated and shifted,
        orientations rotated (scale does not touch a rotation)."""
        poses = np.array(traj.poses)
        poses[:, :3, :3] = self.rotation @ traj.rotations
        poses[:, :3, 3] = self.scale * traj.positions @ self.rotation.T + self.translation
        return Trajectory._trusted(traj.stamps, poses)  # R is orthonormal from the SVD


def umeyama(x: np.ndarray, y: np.ndarray, with_scale: bool = False) -> Alignment:
    """Least-squares ``(R, t, c)`` minimising ``sum ||y_i - (c R x_i + t)||^2``.

    ``x`` and ``y`` are (N, 3) corresponding points (rows). Means (eq. 34, 35), variance of x
    (eq. 36), covariance ``Sigma_xy = 1/n sum (y_i - mu_y)(x_i - mu_x)^T`` (eq. 38) and its SVD
    ``U D V^T``; ``S = diag(1, 1, -1)`` when ``det U det V < 0`` (eq. 43), ``R = U S V^T``
    (eq. 40), ``c = tr(D S) / sigma_x^2`` (eq. 42), ``t = mu_y - c R mu_x`` (eq. 41).

    The solution is unique only when ``rank(Sigma_xy) >= m - 1`` = 2 (text after eq. 43): a
    collinear or single-point set leaves a rotation free and raises :class:`AlignmentError`.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.shape != y.shape or x.ndim != 2 or x.shape[1] != 3:
        raise AlignmentError(f"point sets {x.shape} and {y.shape}; expected two (N, 3) arrays")
    n, m = x.shape
    if n < 3:
        raise AlignmentError(f"{n} point pair(s); Umeyama alignment in 3D needs at least 3")
    mean_x, mean_y = x.mean(axis=0), y.mean(axis=0)
    xc, yc = x - mean_x, y - mean_y
    with np.errstate(over="ignore", invalid="ignore"):
        cov = yc.T @ xc / n
        sigma_x = np.sum(xc * xc) / n
    if not (np.isfinite(cov).all() and np.isfinite(sigma_x)):
        big = max(float(np.abs(x).max()), float(np.abs(y).max()))
        raise AlignmentError(
            f"point sets reach {big:g} (or hold NaN / inf): their covariance overflows; "
            "expected finite coordinates below ~1e150"
        )
    u, d, vt = np.linalg.svd(cov)
    # rank with numpy's matrix_rank tolerance, relative to the largest singular value
    rank = int(np.count_nonzero(d > d[0] * m * np.finfo(float).eps)) if d[0] > 0 else 0
    if rank < m - 1:
        raise AlignmentError(
            f"covariance of the {n} point pairs has rank {rank} (singular values "
            f"{np.array2string(d, precision=3)}); an alignment needs rank >= {m - 1}, the path "
            "is collinear or a single point (use origin alignment instead)"
        )
    s = np.ones(m)
    if np.linalg.det(u) * np.linalg.det(vt) < 0.0:
        s[-1] = -1.0  # a reflection otherwise: keep a right-handed frame
    R = (u * s) @ vt
    c = float(np.sum(d * s) / sigma_x) if with_scale else 1.0
    t = mean_y - c * R @ mean_x
    return Alignment(R, t, c)


def align_se3(est: Trajectory, gt: Trajectory) -> tuple[Trajectory, Alignment]:
    """``est`` rigidly aligned to ``gt`` (Umeyama without scale), and the transform used.
    The trajectories are matched pose by pose (associate them first)."""
    _check_matched(est, gt)
    a = umeyama(est.positions, gt.positions, with_scale=False)
    return a.apply(est), a


def align_sim3(est: Trajectory, gt: Trajectory) -> tuple[Trajectory, Alignment]:
    """``est`` aligned to ``gt`` with scale (Umeyama Sim(3), for monocular estimates)."""
    _check_matched(est, gt)
    a = umeyama(est.positions, gt.positions, with_scale=True)
    return a.apply(est), a


def align_origin(est: Trajectory, gt: Trajectory) -> tuple[Trajectory, Alignment]:
    """``est`` moved so that its first pose equals ``gt``'s: ``T = G_0 E_0^-1`` (evo's
    ``align_origin``). Needs no spread of points, so it works on any path."""
    _check_matched(est, gt)
    T = gt.poses[0] @ _se3_inverse(est.poses[0])
    a = Alignment(T[:3, :3], T[:3, 3])
    return a.apply(est), a


def _se3_inverse(T: np.ndarray) -> np.ndarray:
    inv = np.eye(4)
    inv[:3, :3] = T[:3, :3].T
    inv[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return inv


def _check_matched(est: Trajectory, gt: Trajectory) -> None:
    if len(est) != len(gt):
        raise AlignmentError(
            f"estimate has {len(est)} poses, ground truth {len(gt)}; expected pose-by-pose "
            "matched trajectories (run sync.associate first)"
        )
