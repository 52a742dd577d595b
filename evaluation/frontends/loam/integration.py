"""Transform integration, LeGO-LOAM's last odometry stage: chain the scan-to-scan motions.

The scan frame S has base_link's axes at the LiDAR's origin: base_link <- S = E = [I | t_bl],
t_bl the LiDAR's position on base_link (the rotation part of the mount is applied to the
points at projection). The chained pose odom_S <- S(t) is reported as base_link's,
odom <- base_link(t) = E (odom_S <- S(t)) E^-1, with odom = base_link at the first scan.
"""

from __future__ import annotations

import numpy as np


class IntegrationError(ValueError):
    """A motion that is not a finite 4x4 rigid transform."""


class PoseIntegrator:
    """Running pose of the scan frame; ``base_pose`` is odom <- base_link."""

    def __init__(self, lidar_position: np.ndarray) -> None:
        self.E = np.eye(4)
        self.E[:3, 3] = np.asarray(lidar_position, dtype=np.float64)
        self.E_inv = np.linalg.inv(self.E)
        self.pose = np.eye(4)

    def add(self, T: np.ndarray) -> np.ndarray:
        """Append the motion T = S(k-1) <- S(k); returns odom <- base_link."""
        T = np.asarray(T, dtype=np.float64)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise IntegrationError(f"a motion must be a finite 4x4 matrix, got shape {T.shape}")
        R = T[:3, :3]
        if np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0:
            raise IntegrationError("a motion's rotation part must be orthonormal with det +1")
        self.pose = self.pose @ T
        return self.base_pose

    @property
    def base_pose(self) -> np.ndarray:
        return self.E @ self.pose @ self.E_inv
