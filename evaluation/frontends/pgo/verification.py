"""Geometric verification of a loop-closure candidate: point-to-plane ICP (Open3D) between two
keyframe submaps, and the tests a closure must pass before it reaches the pose graph.

Tests, each with the reason a rejection names:

* ``fitness``: the fraction of the query's points with a candidate point within
  ``max_correspondence`` after ICP (the overlap of the two places);
* ``rmse``: the inliers' point-to-plane RMSE (m) after ICP (point-to-point would measure the
  voxel spacing of the downsampled clouds more than the fit);
* ``degenerate``: how well the inliers' target normals fix the horizontal position
  (:func:`~slamgym.evaluation.frontends.pgo.keyframes.weak_direction`: the smaller eigenvalue
  of mean n_xy n_xy^T over their sum, 0.5 isotropic). Between two long parallel walls nothing
  fixes the position along them, and ICP returns wherever it started; such a "match" says
  nothing and is refused;
* ``odometry``: the ICP pose must agree with the pose graph's prediction within the drift the
  odometry can have accumulated between the two keyframes (translation, yaw).

Frames: both submaps in their keyframe's base_link; ``T`` maps query points into the candidate's
frame (candidate<-query).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import open3d as o3d

from slamgym.evaluation.frontends.pgo.keyframes import weak_direction


class VerificationError(ValueError):
    """Bad thresholds or inputs."""


@dataclass(frozen=True)
class Checks:
    """Acceptance thresholds (see the module docstring)."""

    coarse_correspondence: float = 1.0  # m, the first ICP stage
    max_correspondence: float = 0.3  # m, the second stage and the fitness radius
    min_fitness: float = 0.5
    max_rmse: float = 0.05
    min_constraint: float = 0.08  # weak_direction ratio of the inliers' normals
    iterations: int = 30

    def __post_init__(self) -> None:
        for key in ("coarse_correspondence", "max_correspondence", "max_rmse"):
            value = getattr(self, key)
            if not (np.isfinite(value) and value > 0):
                raise VerificationError(f"{key} = {value!r}; expected a positive length (m)")
        if not 0 <= self.min_fitness <= 1:
            raise VerificationError(f"min_fitness = {self.min_fitness!r}; expected 0..1")


@dataclass(frozen=True)
class Verification:
    T: np.ndarray  # candidate<-query after ICP
    fitness: float
    rmse: float
    constraint: float  # weak_direction ratio of the inliers' normals (see module docstring)
    accepted: bool
    reason: str  # "ok" or the first failed test


def cloud(points: np.ndarray, normal_radius: float = 1.0) -> o3d.geometry.PointCloud:
    """An Open3D cloud of ``points`` (M, 3) with normals (needed as an ICP target)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 10:
        raise VerificationError(f"points of shape {pts.shape}; expected (M >= 10, 3)")
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=normal_radius, max_nn=20))
    return pcd


def verify(
    query: o3d.geometry.PointCloud,
    candidate: o3d.geometry.PointCloud,
    init: np.ndarray,
    checks: Checks = Checks(),
) -> Verification:
    """ICP of ``query`` onto ``candidate`` from ``init`` (candidate<-query), then the tests."""
    reg = o3d.pipelines.registration
    plane = reg.TransformationEstimationPointToPlane()
    crit = reg.ICPConvergenceCriteria(max_iteration=checks.iterations)
    T = np.asarray(init, dtype=float)
    for radius in (checks.coarse_correspondence, checks.max_correspondence):
        T = reg.registration_icp(query, candidate, radius, T, plane, crit).transformation
    result = reg.evaluate_registration(query, candidate, checks.max_correspondence, T)
    corr = np.asarray(result.correspondence_set)
    constraint, rmse = 0.0, math.inf
    if len(corr):
        n = np.asarray(candidate.normals)[corr[:, 1]]
        constraint = weak_direction(n)[0]
        p = np.asarray(query.points)[corr[:, 0]] @ T[:3, :3].T + T[:3, 3]
        q = np.asarray(candidate.points)[corr[:, 1]]
        rmse = float(np.sqrt(np.mean(np.einsum("ij,ij->i", p - q, n) ** 2)))
    fitness = float(result.fitness)
    reason = "ok"
    if fitness < checks.min_fitness:
        reason = "fitness"
    elif rmse > checks.max_rmse:
        reason = "rmse"
    elif constraint < checks.min_constraint:
        reason = "degenerate"
    return Verification(np.array(T), fitness, rmse, constraint, reason == "ok", reason)


def yaw_of(T: np.ndarray) -> float:
    return math.atan2(T[1, 0], T[0, 0])


def agrees(T: np.ndarray, T_pred: np.ndarray, max_translation: float, max_yaw: float) -> bool:
    """Whether ``T`` and the prediction ``T_pred`` (same frames) differ by at most
    ``max_translation`` m and ``max_yaw`` rad."""
    delta = np.linalg.inv(T_pred) @ T
    dyaw = abs((yaw_of(delta) + math.pi) % (2 * math.pi) - math.pi)
    return bool(np.linalg.norm(delta[:3, 3]) <= max_translation and dyaw <= max_yaw)
