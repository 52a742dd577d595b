"""A recorded PointCloud2 as one LiDAR revolution: every point's xyz, ring and column.

Reads the fields a Velodyne driver writes (``x y z`` float32, ``intensity``, ``ring`` uint16,
``time`` float32 s) in any order, offsets and endianness, and rebuilds what is missing for the
LiDAR model (:func:`slamgym.rosbag.layout.lidar_config`):

* ``ring``: the ring whose elevation is nearest the point's elevation ``atan2(z, hypot(x, y))``
  (the VLP-16's rings are 2 deg apart; the driver's per-laser height corrections, ~1 cm, move a
  point by < 0.7 deg at the 0.9 m minimum range, so the nearest ring is the right one);
* the column (its firing time): from ``time`` when present, else from the azimuth on
  slamgym's grid (column c fires at azimuth 180 deg - c x 360 deg / columns, c x period /
  columns s after the revolution starts).

``time`` counts from the header stamp: times in [0, period) mean the stamp is the revolution's
start (slamgym, the ROS 2 velodyne driver), times in (-period, 0] that it is its end (the
ROS 1 driver); without ``time`` the layout's ``scan_stamp`` says which. NaN points (an
organised cloud's no-returns), zero ranges and ranges beyond the model's maximum are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError
from slamgym.sensors.lidar_config import LidarConfig

NEEDED = ("x", "y", "z")


@dataclass
class Revolution:
    """One scan: ``start_ns`` (its first firing), ``xyz`` (M, 3) float64 in the LiDAR frame,
    ``rings`` (M,) and ``columns`` (M,) int64, sorted ring by ring then by column."""

    start_ns: int
    xyz: np.ndarray
    rings: np.ndarray
    columns: np.ndarray

    def range_image(self, config: LidarConfig) -> np.ndarray:
        """(rings, columns) float32 ranges (the last point of a cell wins; 0: no point)."""
        out = np.zeros((config.rings, config.columns), np.float32)
        out[self.rings, self.columns] = np.linalg.norm(self.xyz, axis=1)
        return out


def revolution(msg, config: LidarConfig, scan_stamp: str, topic: str) -> Revolution:
    """The :class:`Revolution` of a PointCloud2 ``msg`` for the LiDAR ``config``."""
    cloud = M.cloud_array(msg)
    names = cloud.dtype.names or ()
    missing = [f for f in NEEDED if f not in names]
    if missing:
        raise BagError(
            f"{topic}: PointCloud2 without field(s) {missing} (has {list(names)}); expected at "
            "least x, y, z"
        )
    xyz = np.stack([cloud[a].astype(np.float64) for a in NEEDED], -1)
    r = np.linalg.norm(xyz, axis=1)
    keep = np.isfinite(r) & (r > 0) & (r <= config.max_range)
    xyz = xyz[keep]
    stamp = M.stamp_ns(msg.header)
    period_ns = M.to_ns(config.period)
    n = config.columns
    if "ring" in names:
        rings = cloud["ring"][keep].astype(np.int64)
        bad = np.flatnonzero((rings < 0) | (rings >= config.rings))
        if bad.size:
            raise BagError(
                f"{topic}: a point has ring {rings[bad[0]]}; the {config.rings}-ring model "
                f"expects 0..{config.rings - 1} (choose the LiDAR model with --lidar-model)"
            )
    else:
        elevation = np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1]))
        rings = np.abs(elevation[:, None] - config.elevations[None, :]).argmin(1)
    if "time" in names:
        t = cloud["time"][keep].astype(np.float64)
        if not np.all(np.isfinite(t)):
            raise BagError(f"{topic}: a point's time is not finite (corrupt data?)")
        ends = len(t) and t.min() < -1e-6  # times before the stamp: it marks the end
        start_ns = stamp - period_ns if ends else stamp
        if ends:
            t = t + config.period
        columns = np.clip(np.rint(t * (n / config.period)), 0, n - 1).astype(np.int64)
    else:
        start_ns = stamp if scan_stamp == "start" else stamp - period_ns
        azimuth = np.arctan2(xyz[:, 1], xyz[:, 0])
        columns = np.rint((np.pi - azimuth) * (n / (2 * np.pi))).astype(np.int64) % n
    order = np.argsort(rings * n + columns, kind="stable")
    return Revolution(start_ns, xyz[order], rings[order], columns[order])
