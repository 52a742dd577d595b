"""IMU attitude blending, LeGO-LOAM's transformUpdate (Shan and Englot, IROS 2018): after the
scan-to-map registration, the mapped pose's roll and pitch are moved a small fraction (LeGO-LOAM:
0.002 per mapping) towards the IMU's, which are gravity-referenced; yaw is left alone.

Here the IMU's attitude is its gravity direction: "up" in the scan frame from the IMU's
orientation estimate, against "up" in the map frame (the first scan's, the map being the scan
frame at the first scan). The blend rotates the pose by ``weight`` of the angle between R u_scan
and u_map, about their cross product: the small-angle equivalent of LeGO-LOAM's blend of Euler
angles, without its dependence on the Euler order.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

LEGO_WEIGHT = 0.002


def up_in_scan(quaternion_wxyz: np.ndarray, R_base_imu: np.ndarray) -> np.ndarray:
    """The world's up (3,) in the scan frame (base_link axes) from an IMU orientation
    (world <- imu, w x y z)."""
    w, x, y, z = np.asarray(quaternion_wxyz, dtype=np.float64)
    R_wi = Rotation.from_quat([x, y, z, w]).as_matrix()
    up = np.asarray(R_base_imu, dtype=np.float64) @ (R_wi.T @ np.array([0.0, 0.0, 1.0]))
    return up / np.linalg.norm(up)


def blend(pose: np.ndarray, up_scan: np.ndarray, up_map: np.ndarray, weight: float) -> np.ndarray:
    """``pose`` (4x4 map <- scan) with its tilt moved ``weight`` (0..1) of the way to the IMU's."""
    pose = np.array(pose, dtype=np.float64)
    a = pose[:3, :3] @ np.asarray(up_scan, dtype=np.float64)
    axis = np.cross(a, np.asarray(up_map, dtype=np.float64))
    s = np.linalg.norm(axis)
    if s < 1e-12 or weight <= 0:
        return pose
    angle = np.arctan2(s, float(a @ up_map))
    R = Rotation.from_rotvec(axis / s * (weight * angle)).as_matrix()
    pose[:3, :3] = R @ pose[:3, :3]
    return pose
