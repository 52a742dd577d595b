"""The VLP-16 driver's side of a revolution: ranges to points and the synthetic intensity.

Shared by the simulated sensor (:class:`~slamgym.sensors.lidar.Vlp16`) and by bag replays
(``slamgym.envs.replay_env.ScanGeometry``), so a recorded scan converts exactly as a live one.
"""

from __future__ import annotations

import numpy as np

from slamgym.sensors.lidar_config import LidarConfig


def check_ranges(ranges: np.ndarray, config: LidarConfig) -> np.ndarray:
    """``ranges`` as an array of the scan's (rings, columns) shape, else a ValueError."""
    ranges = np.asarray(ranges)
    shape = (config.rings, config.columns)
    if ranges.shape != shape:
        raise ValueError(f"ranges must have shape {shape}, got {ranges.shape}")
    return ranges


def ranges_to_points(
    ranges: np.ndarray,
    directions: np.ndarray,
    column_times: np.ndarray,
    driver_offsets: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(points (M,3) float64 sensor frame, times (M,) s, rings (M,))`` of a checked scan.

    No-returns (0) are dropped; points are ordered ring by ring, then by column, each in the
    sensor frame at its column's firing time. ``directions`` (rings, columns, 3) are the unit
    rays; ``driver_offsets`` (m per ring, or None) the origin heights the driver adds to z.
    """
    rows, cols = np.nonzero(ranges > 0)
    pts = directions[rows, cols] * ranges[rows, cols].astype(np.float64)[:, None]
    if driver_offsets is not None:
        pts[:, 2] += driver_offsets[rows]
    return pts, column_times[cols], rows


def synthetic_intensity(ranges: np.ndarray, max_range: float) -> np.ndarray:
    """``255 (1 - r / max_range)`` float32 per cell, as in the seed's Webots plugin: higher
    when closer; 0 for no-returns."""
    ranges = ranges.astype(np.float32)
    out = np.float32(255.0) * (np.float32(1.0) - ranges / np.float32(max_range))
    out = np.clip(out, 0.0, 255.0)
    out[ranges <= 0] = 0.0
    return out
