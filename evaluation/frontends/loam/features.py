"""Feature extraction, LeGO-LOAM's stage 2: curvature along each ring, then edge and planar
points spread evenly over ``regions`` sub-regions of every ring.

The points considered are, ring by ring in firing order, those of kept segments and every
``ground_every``-th column of the floor (LeGO-LOAM thins the floor the same way). A point's
curvature is ``(sum of its 10 ring neighbours' ranges - 10 x its range)^2`` (m^2). Points are
not picked where the result would be unreliable: the 5 first and last of a ring, the far side
of a depth jump larger than ``occlusion_m`` (an occluded, not a real, edge) and points whose
two neighbours are both more than ``parallel_ratio`` x range away (a surface nearly parallel to
the beam). In each sub-region the points of highest curvature above ``edge_threshold`` that are
not floor become ``sharp`` (the first ``n_sharp``) and ``less_sharp`` (up to ``n_less_sharp``,
the sharp ones included); the floor points of lowest curvature below ``flat_threshold`` become
``flat`` (up to ``n_flat``). A pick must be the extreme (highest or lowest curvature) of the
candidates among its 5 ring neighbours on each side, so features do not bunch (LeGO-LOAM gets
the same spacing with a sequential greedy loop that blocks each pick's neighbours).
``less_flat`` is, as in LeGO-LOAM, every considered point that is not an edge (floor and walls);
LeGO-LOAM thins it per ring with PCL's voxel grid (``voxel_centroids``, after the deskew) into
the previous scan's planar map and the mapping's surface cloud. With ``n_wall`` > 0 the points
off the floor of lowest curvature below ``flat_threshold`` become ``wall`` (up to ``n_wall``
per sub-region, spaced like the flat ones): LOAM's planar points on the walls. ``outlier``
holds every ``ground_every``-th column of the returns segmentation dropped, on rings from
``outlier_min_ring`` up (LeGO-LOAM's outlier cloud, which its mapping adds to the surfaces).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d

from slamgym.evaluation.frontends.loam.projection import RangeImage


class FeatureError(ValueError):
    """Bad feature-extraction parameters or inputs."""


@dataclass
class Features:
    """Each class is a pair of index arrays (rows, cols) into the range image;
    ``curvature`` (R, C) m^2, NaN where not computed."""

    sharp: tuple[np.ndarray, np.ndarray]
    less_sharp: tuple[np.ndarray, np.ndarray]
    flat: tuple[np.ndarray, np.ndarray]
    less_flat: tuple[np.ndarray, np.ndarray]
    curvature: np.ndarray
    outlier: tuple[np.ndarray, np.ndarray] = (np.zeros(0, int), np.zeros(0, int))
    wall: tuple[np.ndarray, np.ndarray] = (np.zeros(0, int), np.zeros(0, int))


_NEIGHBOURS = 5  # each side, for curvature and for the spacing of picks
_MAX_COLUMN_GAP = 10  # columns; a larger gap in the sequence is not a neighbour


def voxel_centroids(
    xyz: np.ndarray, rings: np.ndarray, size: float
) -> tuple[np.ndarray, np.ndarray]:
    """The centroid of each ring's points in each ``size`` cube (m), and its ring: PCL's
    VoxelGrid, which LeGO-LOAM runs ring by ring on its less-flat points. Keeping one point per
    cube instead (the first in firing order) biases the map: which point comes first depends on
    its range noise, which lies along the beam, so on a wall seen obliquely the kept points sit
    off the wall on one side ahead of the sensor and on the other behind it, as the spin
    direction orders them; the planes fitted to them turned the ``lidar`` odometry by
    ~0.05 deg a scan standing still (docs/lego_loam.md)."""
    if size <= 0:
        raise FeatureError(f"voxel size must be > 0 m, got {size}")
    if len(xyz) == 0:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.asarray(rings).dtype)
    cell = np.floor(xyz / size).astype(np.int64) + (1 << 16)  # +-6.5 km at 0.2 m
    key = (np.asarray(rings).astype(np.int64) << 51) | (cell[:, 0] << 34) | (cell[:, 1] << 17)
    _, first, inverse = np.unique(key | cell[:, 2], return_index=True, return_inverse=True)
    count = np.bincount(inverse).astype(np.float64)
    centre = np.stack([np.bincount(inverse, weights=xyz[:, i]) for i in range(3)], axis=1)
    return centre / count[:, None], np.asarray(rings)[first]


def _rank_in_group(idx: np.ndarray, group: np.ndarray, key: np.ndarray):
    """(idx, rank): the candidates ``idx`` reordered, and each one's rank (0 first) by
    ascending ``key`` within its ``group``."""
    if len(idx) == 0:
        return idx, idx
    g, kk = group[idx], key[idx]
    order = np.lexsort((kk, g))
    g_sorted = g[order]
    first = np.r_[0, np.flatnonzero(g_sorted[1:] != g_sorted[:-1]) + 1]
    counts = np.diff(np.r_[first, len(order)])
    rank = np.arange(len(order)) - np.repeat(first, counts)
    return idx[order], rank


def extract_features(
    image: RangeImage,
    ground: np.ndarray,
    keep: np.ndarray,
    regions: int = 6,
    n_sharp: int = 2,
    n_less_sharp: int = 20,
    n_flat: int = 4,
    edge_threshold: float = 0.1,
    flat_threshold: float = 0.1,
    ground_every: int = 5,
    occlusion_m: float = 0.3,
    parallel_ratio: float = 0.02,
    outlier_min_ring: int = 8,
    n_wall: int = 0,
) -> Features:
    """Edge and planar features of one scan (``ground``, ``keep``: (R, C) bool masks)."""
    if ground.shape != image.shape or keep.shape != image.shape:
        raise FeatureError(
            f"ground {ground.shape} and keep {keep.shape} must match the image {image.shape}"
        )
    if regions < 1 or ground_every < 1 or not 0 <= n_sharp <= n_less_sharp or n_flat < 0:
        raise FeatureError(
            "need regions >= 1, ground_every >= 1, 0 <= n_sharp <= n_less_sharp, n_flat >= 0; "
            f"got {regions}, {ground_every}, {n_sharp}, {n_less_sharp}, {n_flat}"
        )
    n_rings, n_cols = image.shape
    cols_all = np.arange(n_cols)
    mask = keep | (ground & image.valid & (cols_all % ground_every == 0))
    rows, cols = np.nonzero(mask)  # ring by ring, then firing order
    rng = image.range[rows, cols]
    is_ground = ground[rows, cols]
    n = len(rows)
    starts = np.searchsorted(rows, np.arange(n_rings))
    ends = np.searchsorted(rows, np.arange(n_rings), side="right")
    k = _NEIGHBOURS
    pos = np.arange(n)
    inner = (pos - starts[rows] >= k) & (ends[rows] - 1 - pos >= k)
    curv = np.full(n, np.nan)
    if n > 2 * k:
        csum = np.concatenate([[0.0], np.cumsum(rng)])
        i = np.arange(k, n - k)
        curv[i] = (csum[i + k + 1] - csum[i - k] - (2 * k + 1) * rng[i]) ** 2
    curv[~inner] = np.nan
    picked = ~inner
    if n > 1:
        same = (rows[1:] == rows[:-1]) & (cols[1:] - cols[:-1] < _MAX_COLUMN_GAP)
        d1, d2 = rng[:-1], rng[1:]
        for first_far, offsets in (
            (np.flatnonzero(same & (d1 - d2 > occlusion_m)), range(0, -k - 1, -1)),
            (np.flatnonzero(same & (d2 - d1 > occlusion_m)), range(1, k + 2)),
        ):
            for o in offsets:
                j = first_far + o
                j = j[(j >= 0) & (j < n)]
                picked[j[rows[j] == rows[np.clip(j - o, 0, n - 1)]]] = True
        mid = np.arange(1, n - 1)
        ok = (rows[mid - 1] == rows[mid]) & (rows[mid + 1] == rows[mid])
        par = (np.abs(rng[mid - 1] - rng[mid]) > parallel_ratio * rng[mid]) & (
            np.abs(rng[mid + 1] - rng[mid]) > parallel_ratio * rng[mid]
        )
        picked[mid[ok & par]] = True

    label = np.zeros(n, dtype=np.int8)  # 2 sharp, 1 less sharp, -1 flat
    wall = np.zeros(0, dtype=np.int64)
    if n > 2 * k:
        # the region of each point: ``regions`` equal parts of its ring's inner points
        n_inner = np.maximum(ends - starts - 2 * k, 1)[rows]
        region = rows * regions + np.minimum(
            (pos - starts[rows] - k) * regions // n_inner, regions - 1
        )
        c = np.where(picked | np.isnan(curv), np.nan, curv)
        edge_ok = ~np.isnan(c) & (c > edge_threshold) & ~is_ground
        low = ~np.isnan(c) & (c < flat_threshold)
        # LeGO-LOAM picks greedily and blocks each pick's 5 neighbours on either side; here a
        # pick must be the extreme of its +-5 neighbours among the candidates (the same spacing,
        # without the sequential loop)
        size = 2 * k + 1
        hi = np.where(edge_ok, c, -np.inf)
        is_max = edge_ok & (hi >= maximum_filter1d(hi, size, mode="constant", cval=-np.inf))
        idx, rank = _rank_in_group(np.flatnonzero(is_max), region, -c)
        label[idx[rank < n_less_sharp]] = 1
        label[idx[rank < n_sharp]] = 2

        def lowest(ok: np.ndarray, n_pick: int) -> np.ndarray:
            """Up to ``n_pick`` per region of the candidates ``ok``, lowest curvature first."""
            lo = np.where(ok, c, np.inf)
            is_min = ok & (lo <= minimum_filter1d(lo, size, mode="constant", cval=np.inf))
            idx, rank = _rank_in_group(np.flatnonzero(is_min), region, c)
            return idx[rank < n_pick]

        label[lowest(low & is_ground, n_flat)] = -1
        if n_wall > 0:  # LOAM's planar points off the floor (walls), picked like the flat ones
            wall = lowest(low & ~is_ground, n_wall)

    def at(sel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return rows[sel], cols[sel]

    curvature = np.full(image.shape, np.nan)
    curvature[rows, cols] = curv
    rest = np.flatnonzero(label <= 0)  # less flat: every non-edge point, thinned by the user
    dropped = image.valid & ~ground & ~keep
    dropped[:outlier_min_ring] = False
    dropped[:, cols_all % ground_every != 0] = False
    return Features(
        sharp=at(label == 2),
        less_sharp=at(label >= 1),
        flat=at(label == -1),
        less_flat=at(rest),
        curvature=curvature,
        outlier=np.nonzero(dropped),
        wall=at(np.sort(wall)),
    )
