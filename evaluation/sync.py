"""Timestamp association of an estimate with the ground truth, reporting what was matched.

The matching is evo's ``sync.associate_trajectories`` (nearest stamp, ``max_diff`` 0.01 s),
vectorised: start from the trajectory with fewer poses (the estimate on a tie), and for each of
its stamps take the nearest stamp of the other within ``max_diff``. Unlike evo, poses that find
no partner are counted: ``coverage = matched / expected`` (see :func:`expected_matches`), and
coverage below ``min_coverage`` raises instead of silently scoring part of a run.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from slamgym.trajectory import Trajectory

MAX_TIME_DIFF = 0.01  # s, the seed toolkit's (and evo's) association window
MIN_COVERAGE = 0.9  # below this an evaluation scores too little of the run to compare


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


class SyncError(ValueError):
    """Stamps that cannot be associated, or too few of them (coverage below the threshold)."""


@dataclass(frozen=True, eq=False)
class Association:
    """Matched copies of both trajectories and where their poses came from.

    ``gt`` and ``est`` have one pose per match, in time order. Both carry the stamps of the
    trajectory the matching started from (the one with fewer poses), so they stay strictly
    increasing even where one pose of the denser trajectory is the nearest to two stamps (evo
    then duplicates it, and so does this; the metrics use poses only).
    """

    gt: Trajectory
    est: Trajectory
    gt_indices: np.ndarray  # (M,) into the input ground truth
    est_indices: np.ndarray  # (M,) into the input estimate
    n_expected: int
    max_time_diff: float  # the association window used, s

    @property
    def n_matched(self) -> int:
        return len(self.gt_indices)

    @property
    def coverage(self) -> float:
        """Matched / expected poses, in [0, 1]."""
        return min(1.0, self.n_matched / self.n_expected)


def matching_indices(
    stamps_short: np.ndarray, stamps_long: np.ndarray, max_diff: float = MAX_TIME_DIFF
) -> tuple[np.ndarray, np.ndarray]:
    """Indices ``(i_short, i_long)`` of nearest-stamp matches within ``max_diff``.

    The same decisions as evo's ``sync.matching_time_indices`` on sorted stamps, one
    ``searchsorted`` for all: the upper neighbour wins only when strictly nearer, out-of-range
    stamps (beyond the long stamps +- ``max_diff``) are skipped.
    """
    s = np.asarray(stamps_short, dtype=np.float64)
    L = np.asarray(stamps_long, dtype=np.float64)
    in_range = ~((s < L[0] - max_diff) | (s > L[-1] + max_diff))
    up = np.minimum(np.searchsorted(L, s, side="right"), len(L) - 1)
    diff_ub = L[up] - s
    diff_lb = np.where(up > 0, s - L[np.maximum(up - 1, 0)], np.inf)
    take_up = (diff_ub <= max_diff) & (diff_ub < diff_lb)
    take_lo = ~take_up & (diff_lb <= max_diff) & (diff_lb <= diff_ub)
    ok = in_range & (take_up | take_lo)
    i_short = np.flatnonzero(ok)
    i_long = np.where(take_up, up, up - 1)[ok]
    return i_short, i_long


def expected_matches(gt: Trajectory, est: Trajectory) -> int:
    """How many matches a complete estimate would give.

    One per ground-truth pose when the estimate is published at least as often (median step
    within 1.1x of the ground truth's); for a sparser estimate (10 Hz against 100 Hz ground
    truth, keyframes), one per estimate step over the ground truth's span:
    ``min(N_gt, floor(T_gt / median(dt_est)) + 1)``. Medians are robust to the gaps that
    coverage is meant to reveal.
    """
    dt_gt = float(np.median(np.diff(gt.stamps)))
    dt_est = float(np.median(np.diff(est.stamps)))
    if dt_est <= 1.1 * dt_gt:
        return len(gt)
    return int(min(len(gt), np.floor(gt.duration / dt_est + 0.01) + 1))


def associate(
    gt: Trajectory,
    est: Trajectory,
    max_diff: float = MAX_TIME_DIFF,
    min_coverage: float = MIN_COVERAGE,
) -> Association:
    """Associate ``est`` with ``gt`` by nearest timestamp (evo's ``associate_trajectories``).

    Raises :class:`SyncError` when fewer than two poses match or ``coverage < min_coverage``.
    """
    if not (_is_real(max_diff) and max_diff >= 0):
        raise SyncError(f"max_diff = {max_diff!r} s; expected a time difference >= 0")
    if not (_is_real(min_coverage) and 0.0 <= min_coverage <= 1.0):
        raise SyncError(f"min_coverage = {min_coverage!r}; expected a fraction in [0, 1]")
    est_short = len(est) <= len(gt)  # evo: the estimate leads unless strictly longer
    short, long = (est, gt) if est_short else (gt, est)
    i_short, i_long = matching_indices(short.stamps, long.stamps, max_diff)
    gt_idx, est_idx = (i_long, i_short) if est_short else (i_short, i_long)
    n_expected = expected_matches(gt, est)
    if len(i_short) < 2:
        raise SyncError(
            f"{len(i_short)} pose(s) matched within {max_diff:g} s: ground truth spans "
            f"{gt.stamps[0]:.3f}..{gt.stamps[-1]:.3f} s, estimate {est.stamps[0]:.3f}.."
            f"{est.stamps[-1]:.3f} s; expected both on one clock"
        )
    stamps = short.stamps[i_short]
    result = Association(
        gt=gt.subset(gt_idx, stamps=stamps),
        est=est.subset(est_idx, stamps=stamps),
        gt_indices=gt_idx,
        est_indices=est_idx,
        n_expected=n_expected,
        max_time_diff=max_diff,
    )
    if result.coverage < min_coverage:
        raise SyncError(
            f"coverage {result.coverage:.3f} ({result.n_matched} of {n_expected} expected poses "
            f"matched within {max_diff:g} s) is below min_coverage = {min_coverage:g}; the "
            "estimate misses part of the run (pass a lower min_coverage to score it anyway)"
        )
    return result
