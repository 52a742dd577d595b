"""Image projection: a scan's points into a (rings, columns) range image, LeGO-LOAM's stage 1.

A VLP-16 scan is already ordered: ring r fires its column c at ``c * period / columns`` seconds
after the revolution starts. So a point's row is its ring and its column is recovered from its
firing time; points are rotated into the scan frame (base_link's axes at the LiDAR origin) on
the way. Empty pixels (no return) have range 0 and ``valid`` False.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class ProjectionError(ValueError):
    """Points that do not fit the range image (shape, ring or firing time out of range)."""


@dataclass
class RangeImage:
    """``xyz`` (R, C, 3) m, scan frame at each point's firing time; ``range`` (R, C) m, 0 =
    empty; ``valid`` (R, C) bool; ``fraction`` (C,) firing time of each column / period."""

    xyz: np.ndarray
    range: np.ndarray
    valid: np.ndarray
    fraction: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.range.shape


def project(
    points: np.ndarray,
    times: np.ndarray,
    rings: np.ndarray,
    n_rings: int,
    n_columns: int,
    period: float,
    rotation: np.ndarray | None = None,
) -> RangeImage:
    """The range image of one revolution.

    ``points`` (M, 3) m in the LiDAR frame, ``times`` (M,) s since the scan started, ``rings``
    (M,) row indices, as ``FrontendSpec.lidar_points`` returns them; ``rotation`` (3, 3)
    base_link<-lidar (None: identity). A column's points share its firing time.
    """
    points = np.asarray(points, dtype=np.float64)
    times = np.asarray(times, dtype=np.float64)
    rings = np.asarray(rings)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ProjectionError(f"points must have shape (M, 3), got {points.shape}")
    if times.shape != (len(points),) or rings.shape != (len(points),):
        raise ProjectionError(
            f"times {times.shape} and rings {rings.shape} must both have shape ({len(points)},)"
        )
    if not period > 0:
        raise ProjectionError(f"period must be > 0 s, got {period!r}")
    cols = np.rint(times * (n_columns / period)).astype(np.int64)
    if len(points) and (cols.min() < 0 or cols.max() >= n_columns):
        raise ProjectionError(
            f"firing times must lie in [0, {period}) s (columns 0..{n_columns - 1}), got "
            f"{times.min():.6f}..{times.max():.6f} s"
        )
    if len(points) and (rings.min() < 0 or rings.max() >= n_rings):
        raise ProjectionError(
            f"rings must lie in 0..{n_rings - 1}, got {rings.min()}..{rings.max()}"
        )
    rows = rings.astype(np.int64)
    if rotation is not None:
        points = points @ np.asarray(rotation, dtype=np.float64).T
    pixel = rows * n_columns + cols  # one flat index: cheaper than scattering by (rows, cols)
    xyz = np.zeros((n_rings * n_columns, 3))
    rng = np.zeros(n_rings * n_columns)
    xyz[pixel] = points
    # |p| as np.linalg.norm sums it (x^2 + y^2) + z^2, without its overhead
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    rng[pixel] = np.sqrt(x * x + y * y + z * z)
    xyz, rng = xyz.reshape(n_rings, n_columns, 3), rng.reshape(n_rings, n_columns)
    fraction = np.arange(n_columns) / n_columns
    return RangeImage(xyz=xyz, range=rng, valid=rng > 0, fraction=fraction)
