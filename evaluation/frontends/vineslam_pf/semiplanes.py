"""Semiplanes: planes found by RANSAC, bounded by the convex hull of their inliers.

A semiplane (VineSLAM, Aguiar et al.) is a plane ``n . x = d`` (unit normal ``n``, offset
``d`` in metres) with a centroid and a convex boundary, here the convex hull of its inliers
projected into the plane (``scipy.spatial.ConvexHull`` of their extreme points along 64
directions, which are hull vertices: exact for polygons with up to 64 corners, within 0.2 % of
the area for a disc), stored as 3-D vertices in order. In a
hall they are the floor, the walls, the ceiling, ramps and the sides of large machines.

* :func:`fit_semiplanes`: sequential RANSAC on a scan (largest plane first, its inliers
  removed, repeat), each plane refined by least squares (SVD) on its inliers.
* :func:`hulls_overlap`: whether two semiplanes' hulls touch, within a margin, in the plane
  of the first (separating-axis test on the two convex polygons).
* :class:`SemiplaneMap`: the mapped semiplanes; :meth:`SemiplaneMap.add` merges an observed
  one into every mapped one that is the same plane (close normals, small plane distance,
  overlapping hulls) or appends it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import ConvexHull, QhullError


class SemiplaneError(ValueError):
    """Invalid semiplane data or parameters."""


def _cross(a: tuple, b: tuple) -> tuple:
    """Cross product of two 3-tuples of floats, numpy's formula (np.cross on one pair of
    vectors costs ~20 us of argument handling, called thousands of times per scan)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def plane_basis(normal: np.ndarray) -> np.ndarray:
    """(2,3) two orthonormal in-plane axes for the unit ``normal``."""
    n = tuple(np.asarray(normal, dtype=float).tolist())
    a = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)
    u = _cross(n, a)
    # the sequential sum of squares: what np.linalg.norm's dot gives for 3 values
    length = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    u = (u[0] / length, u[1] / length, u[2] / length)
    return np.array([u, _cross(n, u)])


@dataclass
class Semiplane:
    """``normal`` (3,) unit, ``offset`` d (m) with normal . x = d, ``centroid`` (3,),
    ``hull`` (H,3) boundary vertices in order, ``n_points`` inliers it was fitted to."""

    normal: np.ndarray
    offset: float
    centroid: np.ndarray
    hull: np.ndarray
    n_points: int
    _basis: np.ndarray | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def basis(self) -> np.ndarray:
        """(2,3) :func:`plane_basis` of the normal (computed once)."""
        if self._basis is None:
            self._basis = plane_basis(self.normal)
        return self._basis

    def transformed(self, R: np.ndarray, t: np.ndarray) -> Semiplane:
        """The same semiplane seen from another frame: x' = R x + t."""
        n = R @ self.normal
        c = R @ self.centroid + t
        return Semiplane(n, float(n @ c), c, self.hull @ R.T + t, self.n_points)

    @property
    def area(self) -> float:
        """Hull area (m^2)."""
        xy = (self.hull - self.centroid) @ self.basis.T
        x, y = xy[:, 0], xy[:, 1]
        return 0.5 * abs(float(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


#: the 64 directions whose support points stand for a hull's vertices
_ANGLES = np.linspace(0.0, 2.0 * np.pi, 64, endpoint=False)
_DIRECTIONS = np.stack([np.cos(_ANGLES), np.sin(_ANGLES)], axis=1)  # (64,2)


def _hull_in_plane(
    points: np.ndarray, normal: np.ndarray, offset: float, basis: np.ndarray | None = None
) -> np.ndarray | None:
    """Ordered hull vertices (H,3) of ``points`` projected onto the plane; None if flat.
    ``basis``: the normal's :func:`plane_basis`, if known."""
    B = plane_basis(normal) if basis is None else basis
    xy = points @ B.T
    if len(xy) > 64:  # the support points along 64 directions hold the hull's vertices
        # (64,M) with the argmax along its rows: numpy's argmax over the first axis of the
        # (M,64) product copies it transposed (same products, same order, same values)
        xy = xy[np.unique(np.argmax(_DIRECTIONS @ xy.T, axis=1))]
    try:
        hull = ConvexHull(xy)
    except (QhullError, ValueError):
        return None
    v = xy[hull.vertices]  # counter-clockwise in 2-D
    return v @ B + offset * normal


def _refine(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares plane (normal, offset) through ``points``: smallest singular vector."""
    c = points.mean(0)
    _, _, vt = np.linalg.svd(points - c, full_matrices=False)
    n = vt[2]
    return n, float(n @ c)


def fit_semiplanes(
    points: np.ndarray,
    rng: np.random.Generator,
    max_planes: int = 6,
    threshold: float = 0.05,
    min_inliers: int = 80,
    iterations: int = 120,
    score_points: int = 600,
    rings: np.ndarray | None = None,
    min_rings: int = 3,
) -> list[Semiplane]:
    """Semiplanes of a cloud (M,3), largest first. ``threshold`` (m) inlier distance,
    ``min_inliers`` the smallest plane kept, ``iterations`` RANSAC hypotheses per plane (drawn
    with ``rng``, scored all at once on a random subset of ``score_points`` of the points;
    the winner's inliers are then taken from all of them). With ``rings`` (M,) the LiDAR ring
    of each point, a plane whose inliers come from fewer than ``min_rings`` rings (each with
    at least 5 % of them) is dropped with its inliers: the near-horizontal rings sweep cones
    that stay within the threshold of a horizontal plane at the sensor's height for metres,
    a plane that moves with the sensor instead of a surface."""
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise SemiplaneError(f"points must be (M,3), got {points.shape}")
    if threshold <= 0 or min_inliers < 3 or iterations < 1 or max_planes < 1:
        raise SemiplaneError(
            f"need threshold > 0, min_inliers >= 3, iterations >= 1, max_planes >= 1; got "
            f"{threshold}, {min_inliers}, {iterations}, {max_planes}"
        )
    if rings is not None and np.shape(rings) != (len(points),):
        raise SemiplaneError(f"rings must have shape ({len(points)},), got {np.shape(rings)}")
    out: list[Semiplane] = []
    rest = points
    rest_rings = None if rings is None else np.asarray(rings)
    while len(out) < max_planes and len(rest) >= min_inliers:
        tri = rest[rng.integers(0, len(rest), (iterations, 3))]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norm = np.linalg.norm(n, axis=1)
        good = norm > 1e-9
        if not good.any():
            break
        n = n[good] / norm[good, None]
        d = np.einsum("ij,ij->i", n, tri[good, 0])
        sub = rest if len(rest) <= score_points else rest[rng.integers(0, len(rest), score_points)]
        # (hypotheses, points): the counts are row sums (same products as sub @ n.T)
        dist = n @ sub.T
        dist -= d[:, None]
        counts = (np.abs(dist, out=dist) < threshold).sum(1)
        best = int(np.argmax(counts))
        if counts[best] * len(rest) < min_inliers * len(sub):
            break
        inl = np.abs(rest @ n[best] - d[best]) < threshold
        normal, offset = _refine(rest[inl])
        inl = np.abs(rest @ normal - offset) < threshold
        n_inl = int(np.count_nonzero(inl))
        if n_inl < min_inliers:
            break
        inliers = rest[inl]
        normal, offset = _refine(inliers)
        surface = True
        if rest_rings is not None:
            share = np.bincount(rest_rings[inl]) / n_inl
            surface = int((share >= 0.05).sum()) >= min_rings
        if surface:
            basis = plane_basis(normal)
            hull = _hull_in_plane(inliers, normal, offset, basis)
            if hull is not None:
                c = inliers.mean(0)
                c = c - (normal @ c - offset) * normal
                plane = Semiplane(normal, offset, c, hull, n_inl)
                plane._basis = basis
                out.append(plane)
        rest = rest[~inl]
        if rest_rings is not None:
            rest_rings = rest_rings[~inl]
    return out


def hulls_overlap(a: Semiplane, b: Semiplane, margin: float = 0.0) -> bool:
    """Whether the hulls of ``a`` and ``b``, projected into ``a``'s plane, come within
    ``margin`` (m) of each other (separating-axis test of two convex polygons)."""
    B = a.basis
    pa, pb = a.hull @ B.T, b.hull @ B.T
    for poly in (pa, pb):
        edges = np.concatenate([poly[1:], poly[:1]]) - poly  # each vertex to the next
        axes = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        length = np.sqrt((axes * axes).sum(1))
        good = length > 1e-12
        axes = axes[good] / length[good, None]
        sa, sb = pa @ axes.T, pb @ axes.T
        gap = np.maximum(sb.min(0) - sa.max(0), sa.min(0) - sb.max(0))
        if (gap > margin).any():
            return False
    return True


def same_plane(
    a: Semiplane, b: Semiplane, max_angle: float, max_distance: float, margin: float
) -> bool:
    """Close normals (rad), each centroid within ``max_distance`` (m) of the other's plane,
    hulls within ``margin`` (m)."""
    if abs(float(a.normal @ b.normal)) < math.cos(max_angle):
        return False
    if abs(float(a.normal @ b.centroid) - a.offset) > max_distance:
        return False
    if abs(float(b.normal @ a.centroid) - b.offset) > max_distance:
        return False
    return hulls_overlap(a, b, margin)


def merge(a: Semiplane, b: Semiplane) -> Semiplane:
    """One semiplane for two views of the same plane: normal and centroid averaged with the
    inlier counts as weights, the hull of both hulls projected onto the merged plane."""
    nb = b.normal if a.normal @ b.normal >= 0 else -b.normal
    wa, wb = a.n_points, b.n_points
    n = wa * a.normal + wb * nb
    n /= np.linalg.norm(n)
    c = (wa * a.centroid + wb * b.centroid) / (wa + wb)
    d = float(n @ c)
    verts = np.concatenate([a.hull, b.hull])
    verts = verts - np.outer(verts @ n - d, n)
    basis = plane_basis(n)
    hull = _hull_in_plane(verts, n, d, basis)
    if hull is None:
        hull = verts
    out = Semiplane(n, d, c, hull, wa + wb)
    out._basis = basis
    return out


@dataclass(frozen=True)
class MatchConfig:
    """Same-plane test: ``max_angle`` (rad) between normals, ``max_distance`` (m) of the
    centroids from the other plane, ``margin`` (m) between hulls."""

    max_angle: float = math.radians(8.0)
    max_distance: float = 0.25
    margin: float = 0.5


class SemiplaneMap:
    """The mapped semiplanes (map frame); change :attr:`planes` through :meth:`add`."""

    def __init__(self, match: MatchConfig = MatchConfig()) -> None:
        self.match = match
        self.planes: list[Semiplane] = []
        self._stack: tuple | None = None  # (planes list, normals, centroids, offsets)

    def __len__(self) -> int:
        return len(self.planes)

    def _stacked(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The mapped planes' normals (P,3), centroids (P,3) and offsets (P,), kept until
        :attr:`planes` changes."""
        st = self._stack
        if st is None or st[0] is not self.planes or len(st[3]) != len(self.planes):
            st = self._stack = (
                self.planes,
                np.array([p.normal for p in self.planes], dtype=float).reshape(-1, 3),
                np.array([p.centroid for p in self.planes], dtype=float).reshape(-1, 3),
                np.array([p.offset for p in self.planes], dtype=float),
            )
        return st[1], st[2], st[3]

    def find(self, s: Semiplane) -> list[int]:
        """Indices of the mapped semiplanes that are the same plane as ``s``
        (:func:`same_plane`: the normal and distance tests for all of them at once, each a
        sum of the same three products as a dot product, then the hulls' test)."""
        if not self.planes:
            return []
        m = self.match
        normals, centroids, offsets = self._stacked()
        n, c = np.asarray(s.normal, dtype=float), np.asarray(s.centroid, dtype=float)
        close = np.abs((normals * n).sum(1)) >= math.cos(m.max_angle)
        close &= np.abs((normals * c).sum(1) - offsets) <= m.max_distance
        close &= np.abs((centroids * n).sum(1) - s.offset) <= m.max_distance
        return [int(i) for i in np.flatnonzero(close) if hulls_overlap(self.planes[i], s, m.margin)]

    def add(self, s: Semiplane) -> int:
        """Merge ``s`` (map frame) into all matching semiplanes (which become one), or
        append it; returns its index in :attr:`planes`."""
        hits = self.find(s)
        if not hits:
            self.planes.append(s)
            return len(self.planes) - 1
        merged = s
        for i in hits:
            merged = merge(self.planes[i], merged)
        keep = [p for i, p in enumerate(self.planes) if i not in hits]
        self.planes = keep + [merged]
        return len(self.planes) - 1
