"""How to read a bag recorded elsewhere: which topics play which role, and the LiDAR's model.

:class:`BagLayout` is what ``slamgym replay``'s topic options fill in (``--lidar-topic``,
``--imu-topic``, ``--odom-topic``, ``--gt-topic`` / ``--gt``, ``--extrinsics``,
``--lidar-model``, ...); :mod:`slamgym.rosbag.foreign` reads a ROS 1 or ROS 2 bag with it.
A topic left ``None`` is found by its type when the bag has exactly one topic of that type
(LiDAR, IMU); the odometry and the ground truth are read only when named.

LiDAR models (``--lidar-model``) give the ring elevations and the azimuth grid used to rebuild
``ring`` from a point's elevation and ``time`` from its azimuth when the cloud has no such
fields. ``vlp16`` is slamgym's own sensor (:mod:`slamgym.constants`: 16 rings, -15..15 deg every
2 deg, 1800 columns at 10 Hz, the revolution starting behind the sensor at azimuth 180 deg and
turning clockwise seen from above, as :class:`~slamgym.sensors.lidar.LidarConfig`);
``vlp16-hires`` is the Puck Hi-Res (16 rings, -10..10 deg every 4/3 deg), same timing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from slamgym import constants as C
from slamgym.sensors.lidar_config import LidarConfig

#: name -> ring elevations (deg, ascending); the azimuth grid follows from the spin rate
LIDAR_MODELS: dict[str, tuple[float, ...]] = {
    "vlp16": C.LIDAR_ELEVATIONS_DEG,
    "vlp16-hires": tuple(-10.0 + 4.0 / 3.0 * i for i in range(16)),
}
#: the VLP-16's columns per second of spin (0.2 deg at 10 Hz: 1800 firings a revolution)
FIRINGS_PER_SECOND = C.LIDAR_COLUMNS / C.LIDAR_PERIOD
SCAN_STAMPS = ("start", "end")


def lidar_config(model: str = "vlp16", rate_hz: float = 1.0 / C.LIDAR_PERIOD) -> LidarConfig:
    """The :class:`LidarConfig` of a named model spinning at ``rate_hz`` (5-20 Hz on a VLP-16:
    the azimuth step grows with the rate, the firing rate stays)."""
    if model not in LIDAR_MODELS:
        raise ValueError(
            f"unknown LiDAR model {model!r}; expected one of {', '.join(LIDAR_MODELS)}"
        )
    if not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz) and 1 <= rate_hz <= 50):
        raise ValueError(f"LiDAR rate must be a number of Hz in [1, 50], got {rate_hz!r}")
    elevations = LIDAR_MODELS[model]
    return LidarConfig(
        rings=len(elevations),
        columns=round(FIRINGS_PER_SECOND / rate_hz),
        elevations_deg=elevations,
        period=1.0 / rate_hz,
        range_noise_std=0.0,  # a recording's noise is in its points; nothing is drawn
    )


@dataclass(frozen=True)
class BagLayout:
    """The topics and sensor model of a bag not written by ``slamgym record``.

    ``lidar_topic`` (sensor_msgs/PointCloud2), ``imu_topic`` (sensor_msgs/Imu): ``None`` finds
    the bag's only topic of that type (no IMU topic: no IMU). ``odom_topic``
    (nav_msgs/Odometry): wheel odometry for the front-ends that need wheels, in place of
    encoders. Ground truth: ``gt_topic`` (nav_msgs/Odometry, geometry_msgs/PoseStamped,
    PoseWithCovarianceStamped or TransformStamped, world<-base_link) or ``gt_file`` (TUM).
    ``extrinsics_file``: YAML with base_link<-lidar and base_link<-imu (used instead of
    ``/tf_static``; format in :mod:`slamgym.rosbag.extrinsics`). ``base_frame``: the robot
    body frame of ``/tf_static``. ``lidar_model`` / ``lidar_rate_hz``: see
    :func:`lidar_config`. ``scan_stamp``: what a cloud's header stamp marks when its points
    carry no ``time`` (``start`` or ``end`` of the revolution; with ``time``, the sign of the
    times tells).
    """

    lidar_topic: str | None = None
    imu_topic: str | None = None
    odom_topic: str | None = None
    gt_topic: str | None = None
    gt_file: str | Path | None = None
    extrinsics_file: str | Path | None = None
    base_frame: str = "base_link"
    lidar_model: str = "vlp16"
    lidar_rate_hz: float = 1.0 / C.LIDAR_PERIOD
    scan_stamp: str = "start"

    def __post_init__(self) -> None:
        if self.gt_topic is not None and self.gt_file is not None:
            raise ValueError("give the ground truth as gt_topic or gt_file, not both")
        if self.scan_stamp not in SCAN_STAMPS:
            raise ValueError(
                f"scan_stamp = {self.scan_stamp!r}; expected one of {', '.join(SCAN_STAMPS)}"
            )
        lidar_config(self.lidar_model, self.lidar_rate_hz)  # checks both

    @property
    def lidar(self) -> LidarConfig:
        return lidar_config(self.lidar_model, self.lidar_rate_hz)
