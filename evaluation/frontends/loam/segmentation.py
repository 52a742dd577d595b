"""Segmentation: clusters of connected returns on the range image; small clusters are noise.

LeGO-LOAM's criterion (Bogoslavskyi and Stachniss): two neighbouring pixels (left/right along
a ring, wrapping round, or up/down in a column) of ranges d1 >= d2 whose rays are alpha apart
belong to one object when ``beta = atan2(d2 sin(alpha), d1 - d2 cos(alpha)) > theta``: beta is
the angle the surface between them makes with the farther ray, small for a depth jump. Floor
points are not clustered (they are kept as floor). A cluster is kept when it has at least
``min_points`` points, or at least ``min_line_points`` points spread over ``min_rings`` rings
(a thin pole); everything else is dropped, like leaves and people's scattered returns would be.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from slamgym.evaluation.frontends.loam.projection import RangeImage


class SegmentationError(ValueError):
    """Bad segmentation parameters or inputs."""


@dataclass
class Segments:
    """``labels`` (R, C) int: cluster id, -1 for empty pixels and floor; ``keep`` (R, C) bool:
    the pixel is in a kept cluster; ``n_clusters`` kept."""

    labels: np.ndarray
    keep: np.ndarray
    n_clusters: int


def segment(
    image: RangeImage,
    ground: np.ndarray,
    theta_deg: float = 60.0,
    min_points: int = 30,
    min_line_points: int = 5,
    min_rings: int = 3,
) -> Segments:
    """Cluster the non-floor returns of ``image`` (``ground`` (R, C) bool from ground.py)."""
    if ground.shape != image.shape:
        raise SegmentationError(f"ground mask {ground.shape} must match the image {image.shape}")
    if not 0 < theta_deg < 90:
        raise SegmentationError(f"theta_deg must be in (0, 90), got {theta_deg!r}")
    if min(min_points, min_line_points, min_rings) < 1:
        raise SegmentationError(
            f"min_points, min_line_points, min_rings must be >= 1, got "
            f"{min_points}, {min_line_points}, {min_rings}"
        )
    n_rings, n_cols = image.shape
    usable = image.valid & ~ground
    n = n_rings * n_cols
    flat_r = image.range.reshape(-1)
    flat_xyz = image.xyz.reshape(-1, 3)
    tan_theta = np.tan(np.deg2rad(theta_deg))
    heads, tails = [], []
    # neighbour pairs: along the ring (wrapping round), and up the column
    right = np.zeros((n_rings, n_cols), dtype=bool)
    right[:, :-1] = usable[:, :-1] & usable[:, 1:]
    right[:, -1] = usable[:, -1] & usable[:, 0]
    up = np.zeros((n_rings, n_cols), dtype=bool)
    up[:-1] = usable[:-1] & usable[1:]
    a_right = np.flatnonzero(right)
    b_right = np.where(a_right % n_cols == n_cols - 1, a_right - (n_cols - 1), a_right + 1)
    a_up = np.flatnonzero(up)
    for a, b in ((a_right, b_right), (a_up, a_up + n_cols)):
        ra, rb = flat_r[a], flat_r[b]
        # np.take of whole rows: the same values as flat_xyz[a], several times faster
        xa, xb = np.take(flat_xyz, a, axis=0), np.take(flat_xyz, b, axis=0)
        cos_a = np.einsum("ij,ij->i", xa, xb) / (ra * rb)
        np.clip(cos_a, -1.0, 1.0, out=cos_a)
        sin_a = np.sqrt(1.0 - cos_a * cos_a)
        d1, d2 = np.maximum(ra, rb), np.minimum(ra, rb)
        # beta > theta  <=>  d2 sin(alpha) > tan(theta) (d1 - d2 cos(alpha))
        joined = d2 * sin_a > tan_theta * (d1 - d2 * cos_a)
        heads.append(a[joined])
        tails.append(b[joined])
    heads, tails = np.concatenate(heads), np.concatenate(tails)
    graph = csr_matrix((np.ones(len(heads), dtype=np.int8), (heads, tails)), shape=(n, n))
    _, comp = connected_components(graph, directed=False)
    comp = comp.reshape(n_rings, n_cols)
    labels = np.where(usable, comp, -1)
    flat = labels[usable]
    size = np.bincount(flat, minlength=n)
    rows = np.broadcast_to(np.arange(n_rings)[:, None], labels.shape)[usable]
    ring_pairs = np.unique(flat.astype(np.int64) * n_rings + rows)
    n_ring = np.bincount(ring_pairs // n_rings, minlength=n)
    good = (size >= min_points) | ((size >= min_line_points) & (n_ring >= min_rings))
    keep = usable & good[np.maximum(labels, 0)]
    return Segments(labels=labels, keep=keep, n_clusters=int(np.count_nonzero(good & (size > 0))))
