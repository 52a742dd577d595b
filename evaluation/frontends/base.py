"""The front-end protocol: what an odometry/SLAM system sees, and what it must return.

Frames:

* ``base_link``: the robot body (x forward, y left, z up), on the driven wheels' axle.
* ``lidar`` / ``imu`` / ``camera``: the sensors, fixed on base_link; ``FrontendSpec.extrinsics``
  holds base_link<-sensor for each.
* ``odom``: the frame base_link had at the start of the sequence (time 0). A front-end's
  estimate is odom<-base_link, so it is the identity at the start.

A front-end is driven as ``reset(spec)`` once, then ``update(obs, time)`` for every observation
(the reset observation included), and returns its current 4x4 odom<-base_link estimate. It gets
the observation dict of the env and the sim time, never ``info`` or any ground truth.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slamgym import constants as C

# ranges (rings, columns) -> (points (M,3) lidar frame, times (M,) s since scan start, rings (M,))
LidarPoints = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class FrontendSpec:
    """What the robot knows about itself without ground truth: its calibration and sensors.

    ``extrinsics``: sensor name -> 4x4 base_link<-sensor. ``encoder_resolution``: rad per tick.
    ``lidar_period``: s per revolution (one scan). ``lidar_points``: the LiDAR driver's
    ranges -> points conversion (each point in the sensor frame at its own firing time).
    """

    extrinsics: dict[str, np.ndarray]
    wheel_radius: float
    wheel_base: float
    encoder_resolution: float
    lidar_rings: int
    lidar_columns: int
    lidar_min_range: float
    lidar_max_range: float
    lidar_period: float
    lidar_points: LidarPoints = field(repr=False)
    imu_rate_hz: float

    @classmethod
    def nominal(cls, extrinsics: dict[str, np.ndarray], lidar_points: LidarPoints) -> FrontendSpec:
        """The robot's data-sheet calibration (VLP-16, 4096-tick encoders, 200 Hz IMU), for data
        that comes without an env (synthetic scans, recorded sequences)."""
        return cls(
            extrinsics=extrinsics,
            wheel_radius=C.WHEEL_RADIUS,
            wheel_base=C.WHEEL_BASE,
            encoder_resolution=2 * math.pi / 4096,
            lidar_rings=C.LIDAR_RINGS,
            lidar_columns=C.LIDAR_COLUMNS,
            lidar_min_range=C.LIDAR_MIN_RANGE,
            lidar_max_range=C.LIDAR_MAX_RANGE,
            lidar_period=C.LIDAR_PERIOD,
            lidar_points=lidar_points,
            imu_rate_hz=1.0 / C.PHYSICS_TIMESTEP,
        )

    @classmethod
    def from_env(cls, env) -> FrontendSpec:
        """Read the calibration off a SlamEnv (wrapped or not); never its state or ``info``."""
        u = env.unwrapped
        lidar = u.lidar.config
        return cls(
            extrinsics={k: np.array(v, dtype=float) for k, v in u.extrinsics.items()},
            wheel_radius=C.WHEEL_RADIUS,
            wheel_base=C.WHEEL_BASE,
            encoder_resolution=float(u.encoders.resolution),
            lidar_rings=int(lidar.rings),
            lidar_columns=int(lidar.columns),
            lidar_min_range=float(lidar.min_range),
            lidar_max_range=float(lidar.max_range),
            lidar_period=float(lidar.period),
            lidar_points=u.lidar_points,
            imu_rate_hz=float(u.imu.config.rate_hz),
        )


class Frontend(abc.ABC):
    """An odometry or SLAM system under test. Subclasses set ``name``."""

    name: str = "frontend"

    @abc.abstractmethod
    def reset(self, spec: FrontendSpec) -> None:
        """Start a new sequence; the next estimate is relative to the robot's pose now."""

    @abc.abstractmethod
    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        """Consume one observation (sim ``time`` in s); return the 4x4 odom<-base_link."""

    @abc.abstractmethod
    def config(self) -> dict[str, Any]:
        """The resolved configuration as plain JSON-able data, to store next to results."""


def imu_samples(obs: dict[str, Any], missing: str) -> np.ndarray:
    """``obs["imu"]`` as a (K >= 1, 10) float array (gyro xyz, accel xyz, quaternion wxyz).
    ``missing``: the KeyError's message when the observation has none."""
    if "imu" not in obs:
        raise KeyError(missing)
    imu = np.asarray(obs["imu"], dtype=np.float64)
    if imu.ndim != 2 or imu.shape[1] != 10 or len(imu) == 0:
        raise ValueError(f"obs['imu'] must have shape (K, 10) with K >= 1, got {imu.shape}")
    return imu
