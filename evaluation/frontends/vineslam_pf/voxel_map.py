"""The voxel-grid map of point features: per voxel, the feature points' moments and the line
or plane they draw.

VineSLAM registers its point features in a 3-D voxel grid and scores a particle by how close its
features fall to the mapped ones. Scored point to point, the VLP-16's features are biased: its
rings draw circles on the floor and bands on the walls that move with the sensor, so a scan
matches the map best where the rings of earlier scans were, i.e. short of the true motion and
tilted (docs/frontends.md has the figure). So each voxel keeps the count, sum and sum of outer
products of the points that fell in it, and from them (updated for the voxels each scan touches)
the mean and the principal axis of their covariance: for planar features the normal (smallest
eigenvector) and the residual of a query point is its distance to that plane; for corners the
edge direction (largest eigenvector) and the residual is the distance to that line (LOAM's
point-to-plane and point-to-line). A voxel with fewer than ``min_points`` points, or whose
points are not flat (plane map) or not elongated (line map), or are one ring's collinear run (no
second axis), scores a flat ``truncation / 2`` (scoring its mean would bring the ring bias
back). A query in an empty voxel, or outside the box, scores ``truncation``, and every residual
is capped there.

Layout: a dense ``int32`` index grid (-1: empty) over an axis-aligned box of the map frame,
grown when a point falls outside it, pointing into compact per-voxel arrays.
"""

from __future__ import annotations

import math

import numpy as np

from slamgym.evaluation.frontends.vineslam_pf.arrays import column_max, column_min, floor_int


class VoxelMapError(ValueError):
    """Invalid grid parameters or points."""


KINDS = ("plane", "line")


class FeatureVoxelMap:
    """Voxel map of one feature type (``kind`` ``"plane"`` or ``"line"``). Metres, map frame.

    Args: ``voxel`` edge (m); ``truncation`` the largest residual (m); ``min_points`` per
    voxel for a plane or line; ``grow_margin`` room (m) added on a side when the box grows.
    """

    def __init__(
        self,
        kind: str,
        voxel: float = 0.3,
        truncation: float = 0.3,
        min_points: int = 5,
        grow_margin: float = 10.0,
    ) -> None:
        if kind not in KINDS:
            raise VoxelMapError(f"kind must be one of {KINDS}, got {kind!r}")
        for name, value in (("voxel", voxel), ("truncation", truncation), ("grow", grow_margin)):
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise VoxelMapError(f"FeatureVoxelMap {name} must be a number > 0 m, got {value!r}")
        if not isinstance(min_points, int) or min_points < 3:
            raise VoxelMapError(f"min_points must be an integer >= 3, got {min_points!r}")
        self.kind, self.voxel, self.truncation = kind, float(voxel), float(truncation)
        self.min_points, self.grow_margin = min_points, float(grow_margin)
        self.origin = np.zeros(3)
        self.index = np.full((0, 0, 0), -1, np.int32)
        self.count = np.zeros(0)
        self.sum = np.zeros((0, 3))
        self.outer = np.zeros((0, 6))  # xx, xy, xz, yy, yz, zz
        self.mean = np.zeros((0, 3), np.float32)
        self.axis = np.zeros((0, 3), np.float32)
        self.fitted = np.zeros(0, bool)  # a plane / line, else the flat residual below
        self.unfitted = 0.5 * self.truncation

    def __len__(self) -> int:
        """Number of occupied voxels."""
        return len(self.count)

    def _grow(self, lo: np.ndarray, hi: np.ndarray) -> None:
        shape = np.array(self.index.shape)
        cur_lo, cur_hi = self.origin, self.origin + shape * self.voxel
        empty = shape.min() == 0
        if not empty and np.all(lo >= cur_lo) and np.all(hi < cur_hi):
            return
        if empty:
            new_origin = np.floor((lo - self.grow_margin) / self.voxel) * self.voxel
            new_hi = hi + self.grow_margin
            start = np.zeros(3, int)
        else:
            steps = np.ceil(np.maximum(cur_lo - lo, 0.0) / self.voxel).astype(int)
            steps = np.where(steps > 0, steps + int(self.grow_margin / self.voxel), 0)
            start = -steps  # the old origin's voxel index in the new grid is +steps
            new_origin = self.origin + start * self.voxel
            new_hi = np.where(hi >= cur_hi, hi + self.grow_margin, cur_hi)
        new_shape = np.ceil((new_hi - new_origin) / self.voxel).astype(int) + 1
        index = np.full(tuple(new_shape), -1, np.int32)
        if not empty:
            s = -start
            index[s[0] : s[0] + shape[0], s[1] : s[1] + shape[1], s[2] : s[2] + shape[2]] = (
                self.index
            )
        self.origin, self.index = new_origin, index

    def insert(self, points: np.ndarray) -> int:
        """Add map-frame points (M,3); returns how many voxels became occupied."""
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or not np.all(np.isfinite(points)):
            raise VoxelMapError(f"points must be finite (M,3), got shape {points.shape}")
        if len(points) == 0:
            return 0
        self._grow(column_min(points), column_max(points))
        vox = floor_int((points - self.origin) / self.voxel)
        flat = np.ravel_multi_index(vox.T, self.index.shape)
        keys, inverse = np.unique(flat, return_inverse=True)
        slots = self.index.reshape(-1)[keys].astype(np.int64)
        new = slots < 0
        n_new = int(new.sum())
        if n_new:
            slots[new] = len(self.count) + np.arange(n_new)
            self.index.reshape(-1)[keys[new]] = slots[new]
            self.count = np.concatenate([self.count, np.zeros(n_new)])
            self.sum = np.concatenate([self.sum, np.zeros((n_new, 3))])
            self.outer = np.concatenate([self.outer, np.zeros((n_new, 6))])
            self.mean = np.concatenate([self.mean, np.zeros((n_new, 3), np.float32)])
            self.axis = np.concatenate([self.axis, np.zeros((n_new, 3), np.float32)])
            self.fitted = np.concatenate([self.fitted, np.zeros(n_new, bool)])
        k = len(keys)
        x, y, z = points.T
        self.count[slots] += np.bincount(inverse, minlength=k)
        for j, v in enumerate((x, y, z)):
            self.sum[slots, j] += np.bincount(inverse, v, minlength=k)
        for j, v in enumerate((x * x, x * y, x * z, y * y, y * z, z * z)):
            self.outer[slots, j] += np.bincount(inverse, v, minlength=k)
        self._fit(slots)
        return n_new

    def _fit(self, slots: np.ndarray) -> None:
        """Mean and principal axis of the voxels ``slots`` from their moments."""
        n = self.count[slots]
        mu = self.sum[slots] / n[:, None]
        o = self.outer[slots] / n[:, None]
        cov = np.empty((len(slots), 3, 3))
        for (i, j), c in zip(((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)), range(6)):
            cov[:, i, j] = cov[:, j, i] = o[:, c] - mu[:, i] * mu[:, j]
        lam, vec = np.linalg.eigh(cov)  # ascending eigenvalues
        lam = np.maximum(lam, 0.0)
        spread = (0.1 * self.voxel) ** 2  # a second axis: not one ring's collinear run
        if self.kind == "plane":
            axis = vec[:, :, 0]
            shaped = (lam[:, 0] < 0.1 * lam[:, 1]) & (lam[:, 1] > spread)  # flat, 2-D
        else:
            axis = vec[:, :, 2]
            shaped = (lam[:, 1] < 0.1 * lam[:, 2]) & (lam[:, 2] > spread)  # elongated
        self.mean[slots] = mu
        self.axis[slots] = axis
        self.fitted[slots] = (n >= self.min_points) & shaped

    def residual(self, points: np.ndarray) -> np.ndarray:
        """Distance (m) of each point (..., 3) to its voxel's plane / line (or mean), capped at
        ``truncation``; ``truncation`` in empty voxels and outside the box."""
        points = np.asarray(points, dtype=float)
        lead = points.shape[:-1]
        q = points.reshape(-1, 3)
        out = np.full(len(q), self.truncation, np.float32)
        if len(self.count) == 0:
            return out.reshape(lead)
        # the voxel's index axis by axis (1-D arrays: the (K,3) reductions cost more than the
        # arithmetic); as unsigned, a negative index is past the grid's end too
        shape = self.index.shape
        inside = np.ones(len(q), bool)
        flat = np.zeros(len(q), np.int64)
        for j in range(3):
            k = floor_int((q[:, j] - self.origin[j]) / self.voxel)
            inside &= k.view(np.uint64) < shape[j]
            flat *= shape[j]
            flat += k
        inside = np.flatnonzero(inside)
        slot = self.index.reshape(-1)[flat[inside]]
        hit = slot >= 0
        rows, s = inside[hit], slot[hit]
        d = (q[rows] - np.take(self.mean, s, axis=0)).astype(np.float32)
        a = np.take(self.axis, s, axis=0)
        along = np.einsum("ij,ij->i", d, a)
        if self.kind == "plane":
            r2 = along * along
        else:
            dist2 = np.einsum("ij,ij->i", d, d)
            r2 = np.maximum(dist2 - along * along, 0.0)
        r = np.where(self.fitted[s], np.sqrt(r2), self.unfitted)
        out[rows] = np.minimum(r, self.truncation)
        return out.reshape(lead)
