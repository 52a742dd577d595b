"""The prediction's motion from the wheels and the gyro, as VineSLAM forms it.

VineSLAM (Aguiar et al.; its ROS node, MikHut/vineslam) does not drive its particles with the
wheel odometry alone: the odometry increment between two filter updates takes

* x, y from the wheels (z = 0: the robot drives on the floor),
* roll and pitch from the gyro, integrated over the increment,
* yaw as a weighted circular mean of the wheels' and the gyro's, with the gyro's weight the
  larger the more the two disagree: 0.5 below 0.5 deg, 0.8 up to 1.5 deg, 1 beyond. When a
  wheel slips or skids, its yaw is the wrong one, and the gyro's is taken.

Measured on slamgym's uneven floor (docs/vineslam.md): starting from rest, the drive wheels
slip for ~0.6 s and the wheels' yaw runs 0.8 deg per scan from the body's, 5 deg in all, far
outside the filter's yaw noise (~0.2 deg per scan); the map is then built at a wrong yaw and the
estimate keeps it.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.loam.deskew import ImuRotation

#: (disagreement below, gyro's yaw weight): VineSLAM's steps; past the last one the weight is 1
YAW_WEIGHTS = ((math.radians(0.5), 0.5), (math.radians(1.5), 0.8))


def gyro_rotation(gyro: np.ndarray, dt: float) -> np.ndarray:
    """3x3 rotation over the samples ``gyro`` (K,3, rad/s in base_link, ``dt`` s apart, each
    held until the next): frame before the first sample <- frame after the last."""
    return ImuRotation(gyro, dt, dt * len(gyro)).knots[-1]


def yaw_weight(disagreement: float) -> float:
    """The gyro's weight in the yaw for the wheels' and gyro's yaw differing by
    ``disagreement`` rad (absolute value used)."""
    d = abs(disagreement)
    for below, weight in YAW_WEIGHTS:
        if d < below:
            return weight
    return 1.0


def wheel_gyro_increment(wheel: np.ndarray, gyro_rot: np.ndarray) -> np.ndarray:
    """The 4x4 increment base_link(k-1)<-base_link(k) from the wheels' planar increment
    ``wheel`` (4x4) and the gyro's rotation ``gyro_rot`` (3x3) over the same interval."""
    wheel = np.asarray(wheel, dtype=float)
    gyro_rot = np.asarray(gyro_rot, dtype=float)
    if wheel.shape != (4, 4) or gyro_rot.shape != (3, 3):
        raise ValueError(
            f"wheel must be 4x4 and gyro_rot 3x3, got {wheel.shape} and {gyro_rot.shape}"
        )
    yaw_w = Rotation.from_matrix(wheel[:3, :3]).as_euler("ZYX")[0]
    yaw_g, pitch, roll = Rotation.from_matrix(gyro_rot).as_euler("ZYX")
    diff = math.remainder(yaw_g - yaw_w, math.tau)
    w = yaw_weight(diff)
    yaw = math.atan2(
        (1 - w) * math.sin(yaw_w) + w * math.sin(yaw_g),
        (1 - w) * math.cos(yaw_w) + w * math.cos(yaw_g),
    )
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    out[:2, 3] = wheel[:2, 3]
    return out
