"""Per-particle log-likelihood of one scan's observations, batched over all particles.

Point features (VineSLAM's corners and planars): every feature x_j (base_link frame) is moved
into the map by each particle, q_ij = R_i x_j + t_i, and scored by its residual d against the
mapped features of its type in its voxel (:class:`~.voxel_map.FeatureVoxelMap`: distance to the
voxel's plane for planars, to its line for corners), capped at the map's truncation, so points
on people or on unmapped structure cost a bounded amount:

    log L_i(points) = -(1 / 2 sigma^2) * (n_eff / M) * sum_j d(q_ij)^2

Semiplanes: observed semiplane s (base_link) is paired once, at the prior's pose, with the
mapped semiplane it matches (same test as map merging); each particle is then scored by the
angle between R_i n_s and the mapped normal and the distance of R_i c_s + t_i from the
mapped plane:

    log L_i(planes) = -sum_s [ angle_is^2 / (2 sigma_a^2) + dist_is^2 / (2 sigma_d^2) ]

``n_eff`` tempers the point term: the M features of one scan are not independent (their
errors share the map's and the sensor's), and the full product would let one scan collapse
the cloud onto one particle.
"""

from __future__ import annotations

import numpy as np

from slamgym.evaluation.frontends.vineslam_pf.semiplanes import Semiplane, SemiplaneMap
from slamgym.evaluation.frontends.vineslam_pf.voxel_map import FeatureVoxelMap


def point_log_likelihood(
    R: np.ndarray,
    t: np.ndarray,
    features: np.ndarray,
    grid: FeatureVoxelMap,
    sigma: float,
    n_eff: float,
) -> np.ndarray:
    """(N,) log-likelihood of ``features`` (M,3, base_link) for the N poses (R, t)."""
    if len(features) == 0 or len(grid) == 0:
        return np.zeros(len(t))
    q = features[None] @ np.swapaxes(R, 1, 2) + t[:, None, :]  # (N,M,3)
    d = grid.residual(q)
    return -(n_eff / len(features)) * np.sum(d * d, axis=1) / (2.0 * sigma * sigma)


def associate(
    observed: list[Semiplane], mapped: SemiplaneMap, R: np.ndarray, t: np.ndarray
) -> list[tuple[Semiplane, Semiplane]]:
    """Pairs (observed in base_link, mapped) matched at the reference pose (R, t)."""
    pairs = []
    for s in observed:
        hits = mapped.find(s.transformed(R, t))
        if hits:
            # several matches (not merged yet): the largest
            best = max(hits, key=lambda i: mapped.planes[i].n_points)
            pairs.append((s, mapped.planes[best]))
    return pairs


def semiplane_log_likelihood(
    R: np.ndarray,
    t: np.ndarray,
    pairs: list[tuple[Semiplane, Semiplane]],
    sigma_angle: float,
    sigma_distance: float,
) -> np.ndarray:
    """(N,) log-likelihood of the matched semiplane ``pairs`` for the N poses (R, t)."""
    out = np.zeros(len(t))
    for s, m in pairs:
        n = R @ s.normal  # (N,3)
        cos = np.abs(n @ m.normal)
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        c = R @ s.centroid + t
        dist = c @ m.normal - m.offset
        out -= angle**2 / (2 * sigma_angle**2) + dist**2 / (2 * sigma_distance**2)
    return out
