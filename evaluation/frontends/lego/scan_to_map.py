"""Scan-to-map registration, LeGO-LOAM's mapOptimization (Shan and Englot, IROS 2018, sec. III-E;
the matching is LOAM's mapping, Zhang and Singh, RSS 2014, sec. VI).

The scan's corner points (edges, voxelised 0.2 m) and surface points (planar and outlier points,
voxelised 0.4 m) are registered in all six degrees of freedom against the local map's corner and
surface clouds, starting from the odometry's prediction:

* corner: the 5 nearest map corners, all within 1 m; their covariance's largest eigenvalue more
  than 3x the second means a line through their centroid along that eigenvector; the residual is
  the point's distance to the line;
* surface: the 5 nearest map surfaces, all within 1 m; the plane n . x + 1 = 0 fitted to them by
  least squares, kept when all 5 lie within 0.2 m of it; the residual is the point's distance;
* each residual d weighs s = 1 - 0.9 |d| (corners) or 1 - 0.9 |d| / sqrt(range) (surfaces); a
  match with s <= 0.1 is dropped (LOAM's bisquare-like weights). LeGO-LOAM takes sqrt of the
  point's distance from the map origin there; the scan-frame range is used here, so the weight
  does not depend on where the map started;
* Gauss-Newton on the weighted residuals, at most 10 iterations, stopping when the step is below
  0.05 deg and 0.05 cm; the steps are projected onto the directions the first iteration's normal
  matrix constrains (eigenvalue >= 100, ``degeneracy``); fewer than 50 matches: no update.

A prediction or cloud that is not finite, or a step that came out non-finite, is a
:class:`ScanToMapError` naming it: a non-finite pose never leaves the registration.

The pose is x = (tx, ty, tz, roll, pitch, yaw), map <- scan, R = Rz Ry Rx (``loam.optimization``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from slamgym.evaluation.frontends.loam import degeneracy
from slamgym.evaluation.frontends.loam import optimization as opt

NEIGHBOURS = 5
MAX_SQ_DIST = 1.0  # m^2, the 5th neighbour's
LINE_RATIO = 3.0
PLANE_TOLERANCE = 0.2  # m
MIN_WEIGHT = 0.1
MIN_MATCHES = 50
MIN_MAP_CORNERS, MIN_MAP_SURFACES = 10, 100


class ScanToMapError(ValueError):
    """Bad registration inputs, or a step that is not finite."""


@dataclass
class LocalMap:
    """Corner and surface points (N, 3) in the map frame, with their k-d trees."""

    corners: np.ndarray
    surfaces: np.ndarray

    def __post_init__(self) -> None:
        self.corner_tree = cKDTree(self.corners) if len(self.corners) else None
        self.surface_tree = cKDTree(self.surfaces) if len(self.surfaces) else None

    @property
    def usable(self) -> bool:
        return len(self.corners) > MIN_MAP_CORNERS and len(self.surfaces) > MIN_MAP_SURFACES


@dataclass
class Registration:
    """``pose`` 4x4 map <- scan; ``degenerate``: some direction was projected out, with the
    first iteration's ``eigenvalues`` (ascending); ``matches`` (corner, surface) at the last
    iteration; ``iterations`` run; ``updated``: False when the map or the matches were too few."""

    pose: np.ndarray
    degenerate: bool
    eigenvalues: np.ndarray
    matches: tuple[int, int]
    iterations: int
    updated: bool


def _corner_rows(local: LocalMap, q: np.ndarray):
    """(index, gradient (n, 3), distance (n,)) of the corner matches of map-frame points q."""
    if local.corner_tree is None or len(q) == 0:
        return np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
    dist, nn = local.corner_tree.query(q, k=NEIGHBOURS)
    ok = dist[:, -1] ** 2 < MAX_SQ_DIST
    idx = np.flatnonzero(ok)
    P = local.corners[nn[ok]]  # (n, 5, 3)
    c = P.mean(axis=1)
    D = P - c[:, None]
    cov = np.einsum("nki,nkj->nij", D, D) / NEIGHBOURS
    evals, evecs = np.linalg.eigh(cov)
    line = evals[:, 2] > LINE_RATIO * evals[:, 1]
    idx, c, u = idx[line], c[line], evecs[line, :, 2]
    off = q[idx] - c
    perp = off - np.einsum("ni,ni->n", off, u)[:, None] * u
    dist = np.linalg.norm(perp, axis=1)
    grad = perp / np.maximum(dist, 1e-12)[:, None]
    return idx, grad, dist


def _surface_rows(local: LocalMap, q: np.ndarray):
    """(index, normal (n, 3), signed distance (n,)) of the surface matches of map points q."""
    if local.surface_tree is None or len(q) == 0:
        return np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
    d, nn = local.surface_tree.query(q, k=NEIGHBOURS)
    ok = d[:, -1] ** 2 < MAX_SQ_DIST
    idx = np.flatnonzero(ok)
    A = local.surfaces[nn[ok]]  # (n, 5, 3)
    # least squares of A n = -1 (the plane n . x + 1 = 0), by the normal equations
    AtA = np.einsum("nki,nkj->nij", A, A)
    Atb = -A.sum(axis=1)
    good = np.abs(np.linalg.det(AtA)) > 1e-12
    idx, A, AtA, Atb = idx[good], A[good], AtA[good], Atb[good]
    n = np.linalg.solve(AtA, Atb[..., None])[..., 0]
    norm = np.linalg.norm(n, axis=1)
    n, pd = n / norm[:, None], 1.0 / norm
    fits = np.all(np.abs(np.einsum("nki,ni->nk", A, n) + pd[:, None]) <= PLANE_TOLERANCE, axis=1)
    idx, n, pd = idx[fits], n[fits], pd[fits]
    return idx, n, np.einsum("ni,ni->n", q[idx], n) + pd


def _jacobian(x: np.ndarray, p: np.ndarray, grad: np.ndarray) -> np.ndarray:
    """d(grad . (R p + t)) / dx (n, 6) for the unit directions ``grad`` held fixed."""
    _, dR = opt.rotation(x[opt.ROLL], x[opt.PITCH], x[opt.YAW])
    J = np.zeros((len(p), 6))
    J[:, :3] = grad
    for col, D in zip((opt.ROLL, opt.PITCH, opt.YAW), dR):
        J[:, col] = np.einsum("ij,ij->i", grad, p @ D.T)
    return J


def register(
    pose: np.ndarray,
    corners: np.ndarray,
    surfaces: np.ndarray,
    local: LocalMap,
    iterations: int = 10,
    threshold: float = degeneracy.MAPPING_THRESHOLD,
) -> Registration:
    """Refine ``pose`` (4x4 map <- scan, the prediction) so the scan's ``corners`` and
    ``surfaces`` (scan frame, (N, 3)) lie on the local map's lines and planes."""
    corners = np.asarray(corners, dtype=np.float64).reshape(-1, 3)
    surfaces = np.asarray(surfaces, dtype=np.float64).reshape(-1, 3)
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape != (4, 4):
        raise ScanToMapError(f"pose must be 4x4 map <- scan, got {pose.shape}")
    if not np.all(np.isfinite(pose)):
        raise ScanToMapError(f"the predicted pose is not finite: {pose.tolist()!r}")
    for what, cloud in (("corner", corners), ("surface", surfaces)):
        if not np.all(np.isfinite(cloud)):
            bad = int((~np.isfinite(cloud).all(axis=1)).sum())
            raise ScanToMapError(f"{bad} of the scan's {len(cloud)} {what} points are not finite")
    x = opt.from_matrix(pose)
    none = Registration(pose.copy(), False, np.zeros(6), (0, 0), 0, False)
    if not local.usable:
        return none
    surface_range = np.sqrt(np.linalg.norm(surfaces, axis=1))
    proj, done, matches = None, 0, (0, 0)
    for done in range(1, iterations + 1):  # noqa: B007 (reported)
        T = opt.to_matrix(x)
        qc = corners @ T[:3, :3].T + T[:3, 3]
        qs = surfaces @ T[:3, :3].T + T[:3, 3]
        ic, gc, dc = _corner_rows(local, qc)
        is_, gs, ds = _surface_rows(local, qs)
        sc = 1.0 - 0.9 * dc
        ss = 1.0 - 0.9 * np.abs(ds) / surface_range[is_]
        kc, ks = sc > MIN_WEIGHT, ss > MIN_WEIGHT
        matches = (int(kc.sum()), int(ks.sum()))
        if sum(matches) < MIN_MATCHES:
            if proj is None:
                return none
            break
        J = np.r_[
            sc[kc, None] * _jacobian(x, corners[ic[kc]], gc[kc]),
            ss[ks, None] * _jacobian(x, surfaces[is_[ks]], gs[ks]),
        ]
        r = np.r_[sc[kc] * dc[kc], ss[ks] * ds[ks]]
        H, g = J.T @ J, J.T @ r
        if proj is None:
            proj = degeneracy.projection(H, threshold)
        step = proj.step(H, g)
        if not np.all(np.isfinite(step)):
            raise ScanToMapError(
                f"Gauss-Newton step {step!r} at iteration {done} is not finite "
                f"({matches} matches, eigenvalues {proj.eigenvalues!r})"
            )
        x = x + step
        if np.degrees(np.linalg.norm(step[3:])) < 0.05 and 100 * np.linalg.norm(step[:3]) < 0.05:
            break
    return Registration(opt.to_matrix(x), proj.degenerate, proj.eigenvalues, matches, done, True)
