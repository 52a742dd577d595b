"""Degeneracy projection (Zhang, Kaess and Singh, ICRA 2016; used by LeGO-LOAM, Shan and Englot,
IROS 2018, in both its odometry and its mapping).

At the first iteration of a registration, the eigen-decomposition of the normal matrix
H = J^T W J says which directions of the state the correspondences constrain: an eigenvalue below
a threshold (LeGO-LOAM: 10 in featureAssociation, 100 in mapOptimization) marks a direction that
a long, featureless corridor leaves free. Every later Gauss-Newton step is projected onto the
well-constrained eigenvectors, P = V_k V_k^T (LeGO-LOAM's ``matP``), so the free direction keeps
the prediction (the motion model's or odometry's) instead of being driven by noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ODOMETRY_THRESHOLD = 10.0  # LeGO-LOAM featureAssociation
MAPPING_THRESHOLD = 100.0  # LeGO-LOAM mapOptimization


@dataclass
class Projection:
    """``basis`` (n, k): the constrained eigenvectors; ``eigenvalues`` (n,) ascending, all of
    them; ``degenerate``: some direction fell below the threshold."""

    basis: np.ndarray
    eigenvalues: np.ndarray
    degenerate: bool

    def matrix(self) -> np.ndarray:
        """P = V_k V_k^T (n, n)."""
        return self.basis @ self.basis.T

    def step(self, H: np.ndarray, g: np.ndarray) -> np.ndarray:
        """The Gauss-Newton step -H^-1 g, restricted to the constrained directions (solving in
        their basis equals LeGO-LOAM's P (H^-1 g) when H is the matrix P came from)."""
        V = self.basis
        if V.shape[1] == 0:
            return np.zeros(len(g))
        return -V @ np.linalg.solve(V.T @ H @ V, V.T @ g)


def projection(H: np.ndarray, threshold: float) -> Projection:
    """The constrained subspace of the normal matrix ``H`` (n, n): eigenvectors whose eigenvalue
    is at least ``threshold``. As in LeGO-LOAM, directions are dropped from the weakest up, and
    the first one at or above the threshold ends the scan."""
    evals, evecs = np.linalg.eigh(0.5 * (H + H.T))  # ascending
    n_drop = 0
    while n_drop < len(evals) and evals[n_drop] < threshold:
        n_drop += 1
    return Projection(evecs[:, n_drop:], evals, n_drop > 0)
