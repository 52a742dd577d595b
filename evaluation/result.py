"""Result types: per-pose / per-pair errors with evo's statistics, and one evaluation's summary."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Errors:
    """An error per pose (ATE) or per pair (RPE), with evo's ``PE.get_statistic`` figures."""

    values: np.ndarray

    @property
    def rmse(self) -> float:
        return math.sqrt(np.mean(np.power(self.values, 2)))

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))

    @property
    def median(self) -> float:
        return float(np.median(self.values))

    @property
    def std(self) -> float:
        return float(np.std(self.values))

    @property
    def max(self) -> float:
        return float(np.max(self.values))

    @property
    def min(self) -> float:
        return float(np.min(self.values))

    def stats(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in ("rmse", "mean", "median", "std", "min", "max")}


@dataclass(frozen=True, eq=False)
class RelativeErrors:
    """RPE over the pose pairs ``(i, j)`` a path distance ``delta_m`` apart."""

    i: np.ndarray  # (M,) pair starts, indices into the associated trajectories
    j: np.ndarray  # (M,) pair ends
    translation: Errors  # ||trans(E_ij)||, m
    rotation_deg: Errors  # angle(rot(E_ij)), degrees
    delta_m: float
    pairs_from: str  # "estimate" or "reference": whose path the pairs were chosen along

    @property
    def rte_pct(self) -> float:
        """Mean translation error / Δ x 100 (the seed's eq. 3.4, normalised by Δ)."""
        return self.translation.mean / self.delta_m * 100.0

    @property
    def rre_deg_per_m(self) -> float:
        """Mean rotation angle / Δ, degrees per metre (the seed's eq. 3.5)."""
        return self.rotation_deg.mean / self.delta_m


@dataclass(frozen=True)
class EvaluationResult:
    """One estimate scored against the ground truth, as the seed's toolkit ``eval`` reports it.

    Errors are over the associated poses; ``distance_m`` is the ground truth's path length over
    them, ``coverage`` the share of expected poses that found a partner in time.
    """

    ate_m: float  # RMSE of position error after SE(3) Umeyama alignment
    rte_pct: float
    rre_deg_per_m: float
    coverage: float
    distance_m: float
    n_poses: int  # associated pose pairs the metrics used
    delta_m: float
    n_pairs: int  # RPE pairs
    ate_max_m: float
    rte_m: float  # mean relative translation error, m
    rre_deg: float  # mean relative rotation error, degrees
    n_expected: int
    duration_s: float
    pairs_from: str
    max_time_diff_s: float

    def as_dict(self) -> dict:
        return asdict(self)

    def lines(self) -> list[str]:
        return [
            f"poses        {self.n_poses} associated, {self.duration_s:.1f} s, "
            f"{self.distance_m:.1f} m of ground truth",
            f"coverage     {self.coverage:.3f}  ({self.n_poses} of {self.n_expected} expected "
            f"poses within {self.max_time_diff_s:g} s)",
            f"ATE          {self.ate_m:.4f} m   (RMSE after SE(3) alignment; max "
            f"{self.ate_max_m:.4f} m)",
            f"RTE          {self.rte_pct:.3f} %   (mean {self.rte_m:.4f} m over {self.n_pairs} "
            f"pairs {self.delta_m:g} m apart along the {self.pairs_from})",
            f"RRE          {self.rre_deg_per_m:.4f} deg/m   (mean {self.rre_deg:.4f} deg)",
        ]
