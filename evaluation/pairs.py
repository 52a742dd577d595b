"""Pose pairs a path distance Δ apart: evo's ``filters.filter_pairs_by_path(all_pairs=True)``.

evo, for every start pose ``i`` (all but the last), takes the first ``j > i`` minimising
``|(d_j - d_i) - Δ|`` over the accumulated distances ``d`` (``np.argmin``, first on ties) and
keeps ``(i, j)`` when that value is ``<= tol``. evo loops over ``i`` with an O(N) scan each;
here ``d_j - d_i - Δ`` is non-decreasing in ``j`` (float subtraction is monotone), so the
minimiser is found for all ``i`` at once by binary search: O(N log N), and the same float
expressions, hence the same pairs, bit for bit.
"""

from __future__ import annotations

import numpy as np


def _lower_bound(d: np.ndarray, i: np.ndarray, lo: np.ndarray, hi: np.ndarray, thr, delta):
    """For each row: the first ``j`` in ``[lo, hi)`` with ``(d[j] - d[i]) - delta >= thr``,
    or ``hi`` if none; all rows bisected together."""
    lo, hi = lo.copy(), hi.copy()
    while True:
        active = lo < hi
        if not active.any():
            return lo
        mid = (lo + hi) // 2
        midc = np.minimum(mid, len(d) - 1)
        go_left = active & (((d[midc] - d[i]) - delta) >= thr)
        go_right = active & ~go_left
        hi = np.where(go_left, mid, hi)
        lo = np.where(go_right, mid + 1, lo)


def pairs_by_path(distances: np.ndarray, delta: float, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Index arrays ``(i, j)`` of the pairs ``delta`` (± ``tol``) metres apart along the path,
    given the accumulated ``distances`` (N,) of the poses (``Trajectory.distances``)."""
    d = np.asarray(distances, dtype=np.float64)
    n = len(d)
    i = np.arange(n - 1)
    lo, end = i + 1, np.full(n - 1, n)
    # k: first j with a non-negative residual; below it the residuals are negative.
    k = _lower_bound(d, i, lo, end, 0.0, delta)
    has_pos = k < n
    has_neg = k > lo
    kn = np.maximum(k - 1, 0)
    g_neg = (d[kn] - d[i]) - delta  # the negative residual nearest zero
    # its first occurrence: a stationary stretch repeats d, and argmin takes the first
    first_neg = _lower_bound(d, i, lo, np.where(has_neg, k - 1, lo), g_neg, delta)
    g_pos = (d[np.minimum(k, n - 1)] - d[i]) - delta
    # a tie goes to the lower index, which is the negative side's
    use_neg = has_neg & (~has_pos | (np.abs(g_neg) <= np.abs(g_pos)))
    j = np.where(use_neg, first_neg, k)
    err = np.where(use_neg, np.abs(g_neg), np.abs(g_pos))
    keep = err <= tol  # evo skips a pair when its residual is > tol
    return i[keep], j[keep]
