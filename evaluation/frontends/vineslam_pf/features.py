"""Corner and planar point features of one scan: a thin adapter over the LeGO-LOAM stages in
:mod:`slamgym.evaluation.frontends.loam` (projection, ground, segmentation, curvature along
each ring), so VineSLAM and the LiDAR odometry use one smoothness descriptor.

* corners: LeGO-LOAM's ``less_sharp`` points (highest curvature, spread over each ring's
  sub-regions, never floor), the ``max_corners`` of highest curvature kept;
* planars: every scored point (kept segments and the thinned floor) with curvature below
  ``planar_threshold``, thinned to one per ``planar_voxel`` and capped at ``max_planars``.
  LeGO-LOAM takes its planars from the floor only; VineSLAM's come from every surface, so the
  walls' low-curvature points count too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slamgym.evaluation.frontends.loam.features import extract_features as loam_features
from slamgym.evaluation.frontends.loam.ground import extract_ground
from slamgym.evaluation.frontends.loam.projection import project
from slamgym.evaluation.frontends.loam.segmentation import segment
from slamgym.evaluation.frontends.vineslam_pf.arrays import column_max, column_min, floor_int


class FeatureError(ValueError):
    """Scan arrays or parameters that do not fit together."""


@dataclass(frozen=True)
class FeatureConfig:
    """``max_corners`` per scan; ``planar_threshold`` (m^2, LeGO-LOAM's curvature units);
    ``planar_voxel`` (m) the voxel planars are thinned to; ``max_planars`` after thinning."""

    max_corners: int = 200
    planar_threshold: float = 0.1
    planar_voxel: float = 0.6
    max_planars: int = 400

    def __post_init__(self) -> None:
        if self.max_corners < 0 or self.max_planars < 0:
            raise FeatureError(
                f"max_corners and max_planars must be >= 0, got {self.max_corners}, "
                f"{self.max_planars}"
            )
        if not self.planar_threshold > 0 or not self.planar_voxel > 0:
            raise FeatureError(
                f"planar_threshold and planar_voxel must be > 0, got {self.planar_threshold}, "
                f"{self.planar_voxel}"
            )


def voxel_first(points: np.ndarray, voxel: float) -> np.ndarray:
    """Index of the first point in each occupied voxel of edge ``voxel`` (m), ordered by the
    voxels' keys (what ``np.unique(key, return_index=True)`` gives)."""
    m = len(points)
    if m == 0:
        return np.zeros(0, np.int64)
    k = floor_int(points / voxel)
    k -= column_min(k)
    span = column_max(k) + 1
    key = (k[:, 0] * span[1] + k[:, 1]) * span[2] + k[:, 2]
    # one sort of (key, index) pairs packed in an int64 (the stable argsort np.unique does for
    # the first index is twice as slow); the first of each key's run is its first point
    if int(span[0]) * int(span[1]) * int(span[2]) < np.iinfo(np.int64).max // m:
        packed = np.sort(key * m + np.arange(m))
        keys = packed // m
        first = np.empty(len(packed), bool)
        first[0] = True
        np.not_equal(keys[1:], keys[:-1], out=first[1:])
        return packed[first] % m
    return np.unique(key, return_index=True)[1]


def extract_features(
    points: np.ndarray,
    times: np.ndarray,
    rings: np.ndarray,
    n_rings: int,
    n_columns: int,
    period: float,
    cfg: FeatureConfig = FeatureConfig(),
    rng: np.random.Generator | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(corners (K,3), planars (L,3)) in the frame of ``points`` (M,3), given as the LiDAR
    driver returns them (``times`` s since the scan start, ``rings`` row indices). Past the
    caps, planars are subsampled with ``rng`` (evenly without one)."""
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or np.shape(rings) != (len(points),):
        raise FeatureError(
            f"points (M,3) and rings (M,) must match, got {points.shape}, {np.shape(rings)}"
        )
    if len(points) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3))
    image = project(points, times, rings, n_rings, n_columns, period)
    ground = extract_ground(image)
    feats = loam_features(image, ground, segment(image, ground).keep)
    curv = feats.curvature
    r, c = feats.less_sharp
    if len(r) > cfg.max_corners:
        top = np.argsort(-curv[r, c])[: cfg.max_corners]
        r, c = r[top], c[top]
    corners = image.xyz[r, c]
    flat = np.isfinite(curv) & (curv < cfg.planar_threshold)
    planars = image.xyz[flat]
    planars = planars[np.sort(voxel_first(planars, cfg.planar_voxel))]
    if len(planars) > cfg.max_planars:
        if rng is None:
            pick = np.linspace(0, len(planars) - 1, cfg.max_planars).astype(int)
        else:
            pick = rng.choice(len(planars), cfg.max_planars, replace=False)
        planars = planars[pick]
    return corners, planars
