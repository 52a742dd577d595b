"""Scan Context (Kim & Kim, IROS 2018): a place descriptor of a 3D scan, its ring key for
retrieval, and the column-shift distance that also estimates the yaw between two scans.

The descriptor is an egocentric polar grid around the sensor (``num_rings`` rings out to
``max_radius``, ``num_sectors`` azimuth sectors); each bin holds the highest point in it (m above
``floor_offset`` below base_link, 0 = empty). A revisit seen from another heading shifts the
grid's columns, so the distance between two descriptors is the smallest, over column shifts,
of the mean cosine distance of their columns (paper eq. 5-6); the best shift is the relative
yaw. The ring key, per ring the fraction of occupied sectors (paper eq. 8), does not change with
heading, so candidate places can be looked up by it first.

Frames: points in base_link (x forward, y left, z up), the keyframe's.
"""

from __future__ import annotations

import math

import numpy as np


class ScanContextError(ValueError):
    """Bad descriptor parameters or inputs."""


class ScanContext:
    """Descriptor maker. ``max_radius`` (m), ``floor_offset`` (m, base_link above the floor's
    lowest expected points, so that floor heights are >= 0)."""

    def __init__(
        self,
        num_rings: int = 20,
        num_sectors: int = 60,
        max_radius: float = 20.0,
        floor_offset: float = 0.3,
    ) -> None:
        if num_rings < 1 or num_sectors < 2:
            raise ScanContextError(
                f"num_rings = {num_rings!r}, num_sectors = {num_sectors!r}; expected >= 1 and >= 2"
            )
        if not (np.isfinite(max_radius) and max_radius > 0):
            raise ScanContextError(f"max_radius = {max_radius!r}; expected a positive length (m)")
        self.num_rings = int(num_rings)
        self.num_sectors = int(num_sectors)
        self.max_radius = float(max_radius)
        self.floor_offset = float(floor_offset)

    @property
    def sector_rad(self) -> float:
        return 2 * math.pi / self.num_sectors

    def describe(self, points: np.ndarray) -> np.ndarray:
        """(num_rings, num_sectors) max heights of ``points`` (M, 3), base_link frame."""
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ScanContextError(f"points have shape {points.shape}; expected (M, 3)")
        r = np.hypot(points[:, 0], points[:, 1])
        keep = (r < self.max_radius) & (r > 1e-6)
        r, p = r[keep], points[keep]
        ring = np.minimum((r / self.max_radius * self.num_rings).astype(int), self.num_rings - 1)
        azimuth = np.arctan2(p[:, 1], p[:, 0]) % (2 * math.pi)
        sector = np.minimum((azimuth / self.sector_rad).astype(int), self.num_sectors - 1)
        height = np.maximum(p[:, 2] + self.floor_offset, 1e-3)  # a hit is never "empty"
        out = np.zeros(self.num_rings * self.num_sectors)
        np.maximum.at(out, ring * self.num_sectors + sector, height)
        return out.reshape(self.num_rings, self.num_sectors)

    @staticmethod
    def ring_key(descriptor: np.ndarray) -> np.ndarray:
        """(num_rings,) occupied fraction of each ring: invariant to the heading."""
        return (np.asarray(descriptor) > 0).mean(axis=1)

    def distance(self, query: np.ndarray, candidate: np.ndarray) -> tuple[float, float]:
        """(distance in [0, 1], yaw rad) between two descriptors; ``yaw`` is the heading of the
        query's base_link in the candidate's, to one sector. Columns empty in either are left
        out of the mean (an all-empty pair is distance 1)."""
        q = np.asarray(query, dtype=float)
        c = np.asarray(candidate, dtype=float)
        if q.shape != c.shape or q.shape != (self.num_rings, self.num_sectors):
            raise ScanContextError(
                f"descriptors of shape {q.shape} and {c.shape}; expected "
                f"{(self.num_rings, self.num_sectors)} each"
            )
        # all shifts at once: shifted[s] = query's columns rolled by s sectors
        idx = np.arange(self.num_sectors)[None, :] - np.arange(self.num_sectors)[:, None]
        shifted = q[:, idx % self.num_sectors]  # (rings, shifts, sectors)
        qn = np.linalg.norm(q, axis=0)[idx % self.num_sectors]  # (shifts, sectors)
        cn = np.linalg.norm(c, axis=0)[None, :]
        dots = np.einsum("rsk,rk->sk", shifted, c)
        valid = (qn > 0) & (cn > 0)
        cos = np.where(valid, dots / np.where(valid, qn * cn, 1.0), 0.0)
        n = valid.sum(axis=1)
        dist = np.where(n > 0, 1.0 - cos.sum(axis=1) / np.maximum(n, 1), 1.0)
        best = int(np.argmin(dist))
        yaw = (best * self.sector_rad + math.pi) % (2 * math.pi) - math.pi
        return float(dist[best]), float(yaw)


class ScanContextDatabase:
    """Stored descriptors and ring keys of keyframes, searched by ring key then distance."""

    def __init__(self, maker: ScanContext) -> None:
        self.maker = maker
        self.ids: list[int] = []
        self.keys: list[np.ndarray] = []
        self.descriptors: list[np.ndarray] = []

    def add(self, keyframe_id: int, descriptor: np.ndarray) -> None:
        self.ids.append(int(keyframe_id))
        self.keys.append(ScanContext.ring_key(descriptor))
        self.descriptors.append(np.asarray(descriptor, dtype=float))

    def search(
        self, descriptor: np.ndarray, allowed: set[int] | None = None, top_k: int = 10
    ) -> list[tuple[int, float, float]]:
        """Best matches ``(keyframe_id, distance, yaw)`` by distance, among the ``top_k``
        nearest ring keys of the ``allowed`` ids (all if None)."""
        rows = [k for k, i in enumerate(self.ids) if allowed is None or i in allowed]
        if not rows:
            return []
        key = ScanContext.ring_key(descriptor)
        d_key = np.linalg.norm(np.array([self.keys[k] for k in rows]) - key, axis=1)
        nearest = [rows[k] for k in np.argsort(d_key)[:top_k]]
        out = []
        for k in nearest:
            dist, yaw = self.maker.distance(descriptor, self.descriptors[k])
            out.append((self.ids[k], dist, yaw))
        return sorted(out, key=lambda m: m[1])
